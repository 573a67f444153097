#include "device/texts.hpp"

#include <QStringList>

namespace rwp::device {

QString commandResultText(protocol::CommandResult r) {
    using protocol::CommandResult;
    switch (r) {
    case CommandResult::Ok:
        return QStringLiteral("ok");
    case CommandResult::LinkNotHealthy:
        return QStringLiteral("refused: the link has not been healthy for 500 ms yet");
    case CommandResult::FaultLatched:
        return QStringLiteral("refused: a fault is latched (clear it first)");
    case CommandResult::FaultActive:
        return QStringLiteral("refused: the fault condition is still present");
    case CommandResult::NotAllowedInState:
        return QStringLiteral("refused: not allowed in the current state");
    case CommandResult::InvalidArgument:
        return QStringLiteral("refused: invalid argument");
    case CommandResult::Busy:
        return QStringLiteral("refused: busy, a previous change is still pending");
    case CommandResult::Unsupported:
        return QStringLiteral("refused: not supported by this firmware");
    }
    return QStringLiteral("refused");
}

QString bootParamsText(protocol::BootParams b) {
    using protocol::BootParams;
    switch (b) {
    case BootParams::NoStorage:
        return QStringLiteral("this board cannot store parameters: defaults");
    case BootParams::Loaded:
        return QStringLiteral("parameters loaded from the board's memory");
    case BootParams::NoRecord:
        return QStringLiteral("no saved parameters: defaults");
    case BootParams::BadCrc:
        return QStringLiteral("saved parameters damaged (CRC): defaults");
    case BootParams::SchemaMismatch:
        return QStringLiteral("saved parameters are from another firmware version: defaults");
    case BootParams::InvalidValue:
        return QStringLiteral("a saved parameter is out of range: defaults");
    case BootParams::StorageError:
        return QStringLiteral("the board's memory could not be read: defaults");
    }
    return QStringLiteral("unknown boot flag: defaults");
}

QString paramStatusText(protocol::ParamStatus s, const protocol::ParamInfo* info) {
    using protocol::ParamStatus;
    switch (s) {
    case ParamStatus::Ok:
        return {};
    case ParamStatus::UnknownId:
        return QStringLiteral("unknown parameter id");
    case ParamStatus::OutOfRange:
        if (info != nullptr) {
            return QStringLiteral("out of range [%1, %2] %3")
                .arg(static_cast<double>(info->minValue))
                .arg(static_cast<double>(info->maxValue))
                .arg(QString::fromLatin1(info->unit));
        }
        return QStringLiteral("out of range");
    case ParamStatus::NonFinite:
        return QStringLiteral("not a finite number");
    case ParamStatus::NotAllowedInState:
        return QStringLiteral("not allowed while armed (disarm first)");
    case ParamStatus::NotIntegral:
        return QStringLiteral("must be an integer");
    case ParamStatus::Busy:
        return QStringLiteral("busy: a previous change has not taken effect yet");
    case ParamStatus::BadBatch:
        return QStringLiteral("not applied: the group was refused");
    }
    return QStringLiteral("refused");
}

QString faultNames(std::uint32_t faults) {
    if (faults == 0) {
        return QStringLiteral("none");
    }
    QStringList names;
    for (unsigned i = 0; i < 32; ++i) {
        if ((faults & (1u << i)) != 0) {
            names << (i < protocol::fault::kCount ? QString::fromLatin1(protocol::fault::kNames[i])
                                                  : QStringLiteral("bit%1").arg(i));
        }
    }
    return names.join(QStringLiteral(", "));
}

} // namespace rwp::device
