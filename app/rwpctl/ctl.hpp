#pragma once
/// rwpctl's commands (docs/rwpctl.md). run() parses the arguments, opens the link, runs one
/// command and returns the exit code.

#include <QStringList>

namespace rwp::ctl {

/// Exit codes (docs/rwpctl.md "Exit codes").
enum ExitCode : int {
    kExitOk = 0,
    kExitUsage = 2,   ///< bad arguments, unknown parameter, malformed experiment file
    kExitLink = 3,    ///< could not connect, version mismatch, link lost, no answer
    kExitIo = 4,      ///< a recording or report could not be written (disk full, ...)
    kExitRefused = 5, ///< the board refused (value, command, state) or a locked parameter
    kExitAborted = 6, ///< an experiment or recording aborted (fault, lost link, signal)
};

/// @param args the full command line (args[0] is the program)
[[nodiscard]] int run(const QStringList& args);

} // namespace rwp::ctl
