#include "device/links/texts.hpp"

#include <QCoreApplication>
#include <QStringList>

namespace rwp::links {

/// Translation context of these words (shown in the rwpbench window, which installs the
/// translation; rwpctl and the logs stay English): rwp::links::Texts in the .ts files.
struct TextsTr {
    Q_DECLARE_TR_FUNCTIONS(rwp::links::Texts)
};

QString commandResultText(protocol::CommandResult r) {
    using protocol::CommandResult;
    switch (r) {
    case CommandResult::Ok:
        return TextsTr::tr("ok");
    case CommandResult::LinkNotHealthy:
        return TextsTr::tr("refused: the link has not been healthy for 500 ms yet");
    case CommandResult::FaultLatched:
        return TextsTr::tr("refused: a fault is latched (clear it first)");
    case CommandResult::FaultActive:
        return TextsTr::tr("refused: the fault condition is still present");
    case CommandResult::NotAllowedInState:
        return TextsTr::tr("refused: not allowed in the current state");
    case CommandResult::InvalidArgument:
        return TextsTr::tr("refused: invalid argument");
    case CommandResult::Busy:
        return TextsTr::tr("refused: busy, a previous change is still pending");
    case CommandResult::Unsupported:
        return TextsTr::tr("refused: not supported by this firmware");
    case CommandResult::NoEstimatorGains:
        return TextsTr::tr("refused: the Kalman estimator has no gains for the period of this mode");
    case CommandResult::InvalidCombination:
        return TextsTr::tr("refused: this mode with the values in force is not a valid controller");
    }
    return TextsTr::tr("refused");
}

QString bootParamsText(protocol::BootParams b) {
    using protocol::BootParams;
    switch (b) {
    case BootParams::NoStorage:
        return TextsTr::tr("this board cannot store parameters: defaults");
    case BootParams::Loaded:
        return TextsTr::tr("parameters loaded from the board's memory");
    case BootParams::NoRecord:
        return TextsTr::tr("no saved parameters: defaults");
    case BootParams::BadCrc:
        return TextsTr::tr("saved parameters damaged (CRC): defaults");
    case BootParams::SchemaMismatch:
        return TextsTr::tr("saved parameters are from another firmware version: defaults");
    case BootParams::InvalidValue:
        return TextsTr::tr("a saved parameter is out of range: defaults");
    case BootParams::StorageError:
        return TextsTr::tr("the board's memory could not be read: defaults");
    }
    return TextsTr::tr("unknown boot flag: defaults");
}

QString paramStatusText(protocol::ParamStatus s, const protocol::ParamInfo* info) {
    using protocol::ParamStatus;
    switch (s) {
    case ParamStatus::Ok:
        return {};
    case ParamStatus::UnknownId:
        return TextsTr::tr("unknown parameter id");
    case ParamStatus::OutOfRange:
        if (info != nullptr) {
            return TextsTr::tr("out of range [%1, %2] %3")
                .arg(static_cast<double>(info->minValue))
                .arg(static_cast<double>(info->maxValue))
                .arg(QString::fromLatin1(info->unit));
        }
        return TextsTr::tr("out of range");
    case ParamStatus::NonFinite:
        return TextsTr::tr("not a finite number");
    case ParamStatus::NotAllowedInState:
        return TextsTr::tr("not allowed while armed (disarm first)");
    case ParamStatus::NotIntegral:
        return TextsTr::tr("must be an integer");
    case ParamStatus::Busy:
        return TextsTr::tr("busy: a previous change has not taken effect yet");
    case ParamStatus::BadBatch:
        return TextsTr::tr("not applied: the group was refused");
    case ParamStatus::NoEstimatorGains:
        return TextsTr::tr("the Kalman estimator has no gains for this period (built in for 1 ms "
                           "and 20 ms; else set kf_period to it and kf_L*, or estimator = 0)");
    case ParamStatus::InvalidCombination:
        return TextsTr::tr("in range, but not a valid controller with the other values in force");
    }
    return TextsTr::tr("refused");
}

QString faultNames(std::uint32_t faults) {
    if (faults == 0) {
        return TextsTr::tr("none");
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

} // namespace rwp::links
