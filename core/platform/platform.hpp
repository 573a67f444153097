#pragma once
/// The few things the host tools need from the operating system that C++17 does not give
/// portably: where the running program is, where its data files are, and making a written file
/// durable. One file per platform concern, a POSIX and a Windows implementation (platform.cpp);
/// everything above it (device/, the tools, ui/) is written once.
///
/// Host only: the firmware never links this.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace rwp::platform {

/// The name of the data folder under share/: /usr/share/rwp-bench when installed,
/// <build>/share/rwp-bench in a build tree (staged by CMake), <root>/usr/share/rwp-bench in a
/// package unpacked anywhere.
inline constexpr const char* kDataFolderName = "rwp-bench";

/// Absolute path of the running executable, symbolic links resolved; "" if the system does not
/// say (then only RWP_DATA_DIR finds the data).
[[nodiscard]] std::string executablePath();
/// The folder of executablePath() ("" if unknown).
[[nodiscard]] std::string executableDir();

/// The folders that may hold the data files, in the order they are tried: each entry of the
/// environment variable RWP_DATA_DIR (':'-separated, ';' on Windows), then
/// <exe>/../share/rwp-bench. Never the source tree, never the working directory: a tool finds
/// its files relative to its own location wherever it is installed or unpacked.
[[nodiscard]] std::vector<std::string> dataDirCandidates();
/// The first candidate that is a folder, or "" if none is.
[[nodiscard]] std::string dataDir();
/// dataDir() + "/" + relative if that exists (file or folder), else "".
[[nodiscard]] std::string findData(const std::string& relative);
/// Human-readable list of where findData() looked for relative (for error messages).
[[nodiscard]] std::string searchedFor(const std::string& relative);

/// The folders that may hold helper files installed beside the executables but not on PATH
/// (the QEMU firmware image): <exe>, then <exe>/../lib/rwp-bench.
[[nodiscard]] std::vector<std::string> libexecCandidates();

// --- files written to survive a crash (the recorder, the reports, results files) -----------
// File descriptors, so a failed write reports errno (ENOSPC, EFBIG) as it happens.

/// Opens path for writing (created, truncated; binary; not inherited by child processes).
/// @return a descriptor, or -1 with errno set.
[[nodiscard]] int openForWrite(const std::string& path);
/// Writes all n bytes, retrying on EINTR and short writes; false with errno on the first failure.
/// *written (if given) is the number of bytes that did reach the file (a full disk can take part
/// of a buffer).
[[nodiscard]] bool writeAll(int fd, const char* data, std::size_t n, std::size_t* written = nullptr);
/// Cuts the file to size bytes (after a partial write: the file ends on a whole line). @return 0
/// or an errno value.
int truncateFile(int fd, std::uint64_t size);
/// A file-size limit (ulimit -f) makes write() fail with EFBIG instead of killing the process
/// (SIGXFSZ ignored; Windows has no such signal). Idempotent.
void reportFileSizeLimitAsError();
/// Flushes a file's written data to the storage device (fsync; _commit on Windows). @return 0 on
/// success, else an errno value.
int syncFile(int fd);
/// Closes a descriptor. @return 0 or an errno value.
int closeFile(int fd);
/// Renames from to to, replacing to if it exists (rename; MoveFileEx on Windows). @return 0 or
/// an errno value.
int replaceFile(const std::string& from, const std::string& to);
/// Makes a rename in the folder of path durable (fsync of the folder; nothing on Windows, where
/// the rename is durable once MoveFileEx returns with MOVEFILE_WRITE_THROUGH).
void syncFolderOf(const std::string& path);
/// Removes a file; errors are ignored (cleanup of a temporary file).
void removeFile(const std::string& path);

/// A file written as PATH.part and given its name only when complete (synced, renamed, the
/// rename synced): a reader never finds half a file under PATH. On a failure, or when dropped
/// before commit(), the .part is removed. The reports and the results files use it (the recorder
/// keeps its partial rows instead, and does the same steps itself).
class PartFile {
public:
    explicit PartFile(std::string path);
    ~PartFile();
    PartFile(const PartFile&) = delete;
    PartFile& operator=(const PartFile&) = delete;
    /// Creates PATH.part. false: error() says why.
    bool open();
    /// Appends; false (and every later call false) after the first failure.
    bool write(const char* data, std::size_t n);
    /// sync, close, rename to PATH. false: error() says why, and PATH.part is gone.
    bool commit();
    /// Closes and removes PATH.part (nothing if committed).
    void discard();
    /// errno of the first failure, 0 if none.
    [[nodiscard]] int error() const { return m_error; }
    [[nodiscard]] const std::string& path() const { return m_path; }
    [[nodiscard]] const std::string& partPath() const { return m_part; }

private:
    void fail(int e);
    std::string m_path;
    std::string m_part;
    int m_fd = -1;
    int m_error = 0;
    bool m_open = false;
};

/// true if the stream is a terminal (colours and progress lines only then).
[[nodiscard]] bool isTerminal(std::FILE* stream);

// --- stop requests from outside (a command-line tool ends what runs, then exits) -------------

/// Catches SIGINT, SIGTERM and SIGHUP (Windows: Ctrl+C, Ctrl+Break, the console closing) and
/// records them instead of dying; ignores SIGPIPE and makes a file-size limit an error. Once.
void installStopHandler();
/// 0 until a stop was requested, then the signal's number (Windows: SIGINT or SIGTERM).
[[nodiscard]] int stopRequest();
/// "SIGINT", "SIGTERM", "SIGHUP", "a signal"; "" before any.
[[nodiscard]] const char* stopRequestName();
/// A descriptor that becomes readable when a stop is requested (to wake an event loop; read it
/// empty with drainStopWake()); -1 where there is none (Windows: poll stopRequest()).
[[nodiscard]] int stopWakeFd();
void drainStopWake();

// --- serial-port diagnostics (what the system can tell about why a port does not open) ------

/// Who may open a device file, as the file system says (stat; nothing known on Windows).
struct FileAccess {
    bool known = false;          ///< false: no such file, or the system does not say
    std::string owner;           ///< "root"
    std::string group;           ///< "dialout"
    bool groupReadWrite = false; ///< mode g+rw: joining the group would give access
};
[[nodiscard]] FileAccess fileAccess(const std::string& path);
/// true if the calling process may read and write path (access(R_OK|W_OK)).
[[nodiscard]] bool canReadWrite(const std::string& path);
/// true if the calling process is in the group (its primary or a supplementary group).
[[nodiscard]] bool inGroup(const std::string& group);
/// A process that has a file open.
struct FileHolder {
    long pid = 0;
    std::string name; ///< its command name ("screen", "arduino")
};
/// The processes that have path open, as far as /proc lets us see (other users' processes only
/// as root); empty on Windows.
[[nodiscard]] std::vector<FileHolder> processesHolding(const std::string& path);
/// Number of USB devices present with this vendor and product id: the folders of sysfsUsb
/// (Linux: /sys/bus/usb/devices) whose idVendor and idProduct match; 0 on Windows.
[[nodiscard]] int usbDevicesPresent(unsigned vendorId, unsigned productId,
                                    const std::string& sysfsUsb = "/sys/bus/usb/devices");

/// true if path names an existing folder.
[[nodiscard]] bool isDirectory(const std::string& path);
/// true if path names an existing regular file we can read.
[[nodiscard]] bool isReadableFile(const std::string& path);

} // namespace rwp::platform
