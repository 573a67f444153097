#pragma once
/// write(2) a whole buffer, retrying on EINTR and short writes (the recorder and the report
/// writer: a full disk or a file-size limit comes back as false with errno set). Plain C++.

#include <cerrno>
#include <cstddef>
#include <unistd.h>

namespace rwp::device {

/// Writes all n bytes of data to fd; false with errno on the first failure.
inline bool writeAll(int fd, const char* data, std::size_t n) {
    while (n > 0) {
        const ssize_t w = ::write(fd, data, n);
        if (w < 0) {
            if (errno == EINTR) {
                continue;
            }
            return false;
        }
        data += w;
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

} // namespace rwp::device
