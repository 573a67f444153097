#include "core/platform/platform.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <utility>

#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <sys/stat.h>
#include <windows.h>
#else
#include <fcntl.h>
#include <grp.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

#include <fstream>

namespace rwp::platform {

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_stop{0};
#ifndef _WIN32
int g_stopPipe[2] = {-1, -1};
void onStopSignal(int sig) {
    g_stop.store(sig);
    const char c = 1;
    if (g_stopPipe[1] >= 0) {
        (void)!::write(g_stopPipe[1], &c, 1);
    }
}
#else
BOOL WINAPI onConsoleEvent(DWORD type) {
    g_stop.store(type == CTRL_C_EVENT ? SIGINT : SIGTERM);
    return TRUE;
}
#endif

#ifdef _WIN32
constexpr char kListSeparator = ';';
#else
constexpr char kListSeparator = ':';
#endif

std::string normalized(const fs::path& p) {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(p, ec);
    return (ec ? p.lexically_normal() : c).generic_string();
}

} // namespace

std::string executablePath() {
#ifdef _WIN32
    std::wstring buf(MAX_PATH, L'\0');
    for (;;) {
        const DWORD n = GetModuleFileNameW(nullptr, buf.data(), static_cast<DWORD>(buf.size()));
        if (n == 0) {
            return {};
        }
        if (n < buf.size()) {
            buf.resize(n);
            break;
        }
        buf.resize(buf.size() * 2);
    }
    return normalized(fs::path(buf));
#else
    std::string buf(4096, '\0');
    const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
    if (n <= 0) {
        return {};
    }
    buf.resize(static_cast<std::size_t>(n));
    return normalized(fs::path(buf));
#endif
}

std::string executableDir() {
    const std::string exe = executablePath();
    if (exe.empty()) {
        return {};
    }
    return fs::path(exe).parent_path().generic_string();
}

std::vector<std::string> dataDirCandidates() {
    std::vector<std::string> dirs;
    if (const char* env = std::getenv("RWP_DATA_DIR")) {
        std::string list(env);
        std::size_t from = 0;
        while (from <= list.size()) {
            const std::size_t to = list.find(kListSeparator, from);
            const std::string d = list.substr(from, to == std::string::npos ? std::string::npos : to - from);
            if (!d.empty()) {
                dirs.push_back(d);
            }
            if (to == std::string::npos) {
                break;
            }
            from = to + 1;
        }
    }
    const std::string exeDir = executableDir();
    if (!exeDir.empty()) {
        dirs.push_back(normalized(fs::path(exeDir) / ".." / "share" / kDataFolderName));
    }
    return dirs;
}

std::string dataDir() {
    for (const std::string& d : dataDirCandidates()) {
        if (isDirectory(d)) {
            return d;
        }
    }
    return {};
}

std::string findData(const std::string& relative) {
    for (const std::string& d : dataDirCandidates()) {
        const fs::path p = fs::path(d) / relative;
        std::error_code ec;
        if (fs::exists(p, ec)) {
            return p.generic_string();
        }
    }
    return {};
}

std::string searchedFor(const std::string& relative) {
    std::string out;
    for (const std::string& d : dataDirCandidates()) {
        if (!out.empty()) {
            out += ", ";
        }
        out += (fs::path(d) / relative).generic_string();
    }
    return out.empty() ? std::string("(nowhere: the program's location is unknown; set RWP_DATA_DIR)") : out;
}

std::vector<std::string> libexecCandidates() {
    std::vector<std::string> dirs;
    const std::string exeDir = executableDir();
    if (!exeDir.empty()) {
        dirs.push_back(exeDir);
        dirs.push_back(normalized(fs::path(exeDir) / ".." / "lib" / kDataFolderName));
    }
    return dirs;
}

int openForWrite(const std::string& path) {
#ifdef _WIN32
    return ::_open(path.c_str(), _O_WRONLY | _O_CREAT | _O_TRUNC | _O_BINARY | _O_NOINHERIT, _S_IREAD | _S_IWRITE);
#else
    return ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
#endif
}

bool writeAll(int fd, const char* data, std::size_t n, std::size_t* written) {
    if (written != nullptr) {
        *written = 0;
    }
    while (n > 0) {
#ifdef _WIN32
        const unsigned chunk = n > (1U << 30) ? (1U << 30) : static_cast<unsigned>(n);
        const int w = ::_write(fd, data, chunk);
#else
        const ssize_t w = ::write(fd, data, n);
#endif
        if (w < 0) {
            if (errno == EINTR) {
                continue;
            }
            return false;
        }
        data += w;
        n -= static_cast<std::size_t>(w);
        if (written != nullptr) {
            *written += static_cast<std::size_t>(w);
        }
    }
    return true;
}

int truncateFile(int fd, std::uint64_t size) {
#ifdef _WIN32
    return ::_chsize_s(fd, static_cast<long long>(size)) == 0 ? 0 : errno;
#else
    return ::ftruncate(fd, static_cast<off_t>(size)) == 0 ? 0 : errno;
#endif
}

void reportFileSizeLimitAsError() {
#ifndef _WIN32
    (void)std::signal(SIGXFSZ, SIG_IGN);
#endif
}

int closeFile(int fd) {
#ifdef _WIN32
    return ::_close(fd) == 0 ? 0 : errno;
#else
    return ::close(fd) == 0 ? 0 : errno;
#endif
}

int replaceFile(const std::string& from, const std::string& to) {
#ifdef _WIN32
    const std::wstring f = fs::path(from).wstring();
    const std::wstring t = fs::path(to).wstring();
    if (MoveFileExW(f.c_str(), t.c_str(), MOVEFILE_REPLACE_EXISTING | MOVEFILE_WRITE_THROUGH) != 0) {
        return 0;
    }
    return EIO;
#else
    return ::rename(from.c_str(), to.c_str()) == 0 ? 0 : errno;
#endif
}

void syncFolderOf(const std::string& path) {
#ifndef _WIN32
    std::string dir = fs::path(path).parent_path().string();
    if (dir.empty()) {
        dir = ".";
    }
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        (void)::fsync(dfd);
        (void)::close(dfd);
    }
#else
    (void)path;
#endif
}

void removeFile(const std::string& path) {
    std::error_code ec;
    (void)fs::remove(fs::path(path), ec);
}

PartFile::PartFile(std::string path) : m_path(std::move(path)), m_part(m_path + ".part") {}

PartFile::~PartFile() { discard(); }

void PartFile::fail(int e) {
    if (m_error == 0) {
        m_error = e != 0 ? e : EIO;
    }
}

bool PartFile::open() {
    reportFileSizeLimitAsError();
    m_fd = openForWrite(m_part);
    if (m_fd < 0) {
        fail(errno);
        return false;
    }
    m_open = true;
    return true;
}

bool PartFile::write(const char* data, std::size_t n) {
    if (m_fd < 0 || m_error != 0) {
        return false;
    }
    if (!writeAll(m_fd, data, n)) {
        fail(errno);
        return false;
    }
    return true;
}

bool PartFile::commit() {
    if (m_fd < 0 || m_error != 0) {
        if (m_fd < 0) {
            fail(EBADF);
        }
        discard();
        return false;
    }
    if (const int e = syncFile(m_fd); e != 0) {
        fail(e);
        discard();
        return false;
    }
    const int closed = closeFile(m_fd);
    m_fd = -1;
    if (closed != 0) {
        fail(closed);
        discard();
        return false;
    }
    if (const int e = replaceFile(m_part, m_path); e != 0) {
        fail(e);
        discard();
        return false;
    }
    syncFolderOf(m_path);
    m_open = false;
    return true;
}

void PartFile::discard() {
    if (m_fd >= 0) {
        (void)closeFile(m_fd);
        m_fd = -1;
    }
    if (m_open) {
        removeFile(m_part);
        m_open = false;
    }
}

int syncFile(int fd) {
#ifdef _WIN32
    return ::_commit(fd) == 0 ? 0 : errno;
#else
    return ::fsync(fd) == 0 ? 0 : errno;
#endif
}

bool isTerminal(std::FILE* stream) {
#ifdef _WIN32
    return ::_isatty(::_fileno(stream)) != 0;
#else
    return ::isatty(::fileno(stream)) != 0;
#endif
}

void installStopHandler() {
    static bool installed = false;
    if (installed) {
        return;
    }
    installed = true;
#ifndef _WIN32
    if (::pipe(g_stopPipe) == 0) {
        (void)::fcntl(g_stopPipe[0], F_SETFL, O_NONBLOCK);
        (void)::fcntl(g_stopPipe[1], F_SETFL, O_NONBLOCK);
    }
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    (void)::sigaction(SIGINT, &sa, nullptr);
    (void)::sigaction(SIGTERM, &sa, nullptr);
    (void)::sigaction(SIGHUP, &sa, nullptr);
    (void)std::signal(SIGPIPE, SIG_IGN);
#else
    (void)SetConsoleCtrlHandler(onConsoleEvent, TRUE);
#endif
    reportFileSizeLimitAsError();
}

int stopRequest() { return g_stop.load(); }

const char* stopRequestName() {
    switch (g_stop.load()) {
    case 0: return "";
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
#ifndef _WIN32
    case SIGHUP: return "SIGHUP";
#endif
    default: return "a signal";
    }
}

int stopWakeFd() {
#ifndef _WIN32
    return g_stopPipe[0];
#else
    return -1;
#endif
}

void drainStopWake() {
#ifndef _WIN32
    char buf[16];
    while (g_stopPipe[0] >= 0 && ::read(g_stopPipe[0], buf, sizeof buf) > 0) {
    }
#endif
}

FileAccess fileAccess(const std::string& path) {
    FileAccess a;
#ifndef _WIN32
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        return a;
    }
    a.known = true;
    const passwd* pw = ::getpwuid(st.st_uid);
    a.owner = pw != nullptr && pw->pw_name != nullptr ? std::string(pw->pw_name) : std::to_string(st.st_uid);
    const group* g = ::getgrgid(st.st_gid);
    a.group = g != nullptr && g->gr_name != nullptr ? std::string(g->gr_name) : std::to_string(st.st_gid);
    a.groupReadWrite = (st.st_mode & S_IRGRP) != 0 && (st.st_mode & S_IWGRP) != 0;
#else
    (void)path;
#endif
    return a;
}

bool canReadWrite(const std::string& path) {
#ifdef _WIN32
    return ::_access(path.c_str(), 6) == 0;
#else
    return ::access(path.c_str(), R_OK | W_OK) == 0;
#endif
}

bool inGroup(const std::string& name) {
#ifdef _WIN32
    (void)name;
    return false;
#else
    const group* g = ::getgrnam(name.c_str());
    if (g == nullptr) {
        return false;
    }
    if (::getegid() == g->gr_gid) {
        return true;
    }
    const int n = ::getgroups(0, nullptr);
    if (n <= 0) {
        return false;
    }
    std::vector<gid_t> gids(static_cast<std::size_t>(n));
    const int got = ::getgroups(n, gids.data());
    for (int i = 0; i < got; ++i) {
        if (gids[static_cast<std::size_t>(i)] == g->gr_gid) {
            return true;
        }
    }
    return false;
#endif
}

std::vector<FileHolder> processesHolding(const std::string& path) {
    std::vector<FileHolder> out;
#ifndef _WIN32
    std::error_code ec;
    const fs::path want = fs::weakly_canonical(fs::path(path), ec);
    if (ec) {
        return out;
    }
    const long self = static_cast<long>(::getpid());
    for (fs::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
        const std::string pidText = it->path().filename().string();
        if (pidText.empty() || pidText.find_first_not_of("0123456789") != std::string::npos) {
            continue;
        }
        const long pid = std::stol(pidText);
        if (pid == self) {
            continue;
        }
        std::error_code fdErr;
        for (fs::directory_iterator fd(it->path() / "fd", fdErr), fdEnd; !fdErr && fd != fdEnd; fd.increment(fdErr)) {
            std::error_code linkErr;
            const fs::path target = fs::read_symlink(fd->path(), linkErr);
            if (!linkErr && target == want) {
                FileHolder h;
                h.pid = pid;
                std::ifstream comm(it->path() / "comm");
                std::getline(comm, h.name);
                out.push_back(h);
                break;
            }
        }
    }
#else
    (void)path;
#endif
    return out;
}

int usbDevicesPresent(unsigned vendorId, unsigned productId, const std::string& sysfsUsb) {
    int n = 0;
#ifndef _WIN32
    auto readHex = [](const fs::path& p, unsigned& v) {
        std::ifstream in(p);
        std::string t;
        if (!(in >> t)) {
            return false;
        }
        try {
            v = static_cast<unsigned>(std::stoul(t, nullptr, 16));
        } catch (...) {
            return false;
        }
        return true;
    };
    std::error_code ec;
    for (fs::directory_iterator it(fs::path(sysfsUsb), ec), end; !ec && it != end; it.increment(ec)) {
        unsigned v = 0;
        unsigned p = 0;
        if (readHex(it->path() / "idVendor", v) && readHex(it->path() / "idProduct", p) && v == vendorId &&
            p == productId) {
            ++n;
        }
    }
#else
    (void)vendorId;
    (void)productId;
    (void)sysfsUsb;
#endif
    return n;
}

bool isDirectory(const std::string& path) {
    std::error_code ec;
    return !path.empty() && fs::is_directory(fs::path(path), ec);
}

bool isReadableFile(const std::string& path) {
    std::error_code ec;
    if (path.empty() || !fs::is_regular_file(fs::path(path), ec)) {
        return false;
    }
#ifdef _WIN32
    return ::_access(path.c_str(), 4) == 0;
#else
    return ::access(path.c_str(), R_OK) == 0;
#endif
}

} // namespace rwp::platform
