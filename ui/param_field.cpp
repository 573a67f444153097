#include "ui/param_field.hpp"

#include "ui/param_words.hpp"

#include <QStyle>

#include <algorithm>
#include <cmath>

namespace rwp::ui {

QString rangeText(const protocol::ParamInfo& info, AngleUnit u) {
    const QString unit = QString::fromLatin1(info.unit);
    const double f = unitFactor(unit, u);
    const QString shown = unitLabel(unit, u);
    return QStringLiteral("%1 ... %2%3")
        .arg(formatValue(static_cast<double>(info.minValue) * f),
             formatValue(static_cast<double>(info.maxValue) * f),
             shown == QLatin1String("-") ? QString() : QStringLiteral(" ") + shown);
}

ParamField::ParamField(const protocol::ParamInfo& info, QWidget* parent)
    : QLineEdit(parent), m_info(info) {
    setObjectName(QStringLiteral("param_%1").arg(QString::fromLatin1(info.name)));
    setPlaceholderText(tr("unknown"));
    setMinimumWidth(70);
    setMaximumWidth(110);
    setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    connect(this, &QLineEdit::textEdited, this, &ParamField::onTextEdited);
    setState(State::Unknown);
}

const char* ParamField::stateName(State s) {
    switch (s) {
    case State::Unknown:
        return "unknown";
    case State::Applied:
        return "applied";
    case State::Edited:
        return "edited";
    case State::Invalid:
        return "invalid";
    case State::Pending:
        return "pending";
    case State::Refused:
        return "refused";
    }
    return "unknown";
}

double ParamField::factor() const { return unitFactor(QString::fromLatin1(m_info.unit), m_unit); }

QString ParamField::displayUnit() const {
    return unitLabel(QString::fromLatin1(m_info.unit), m_unit);
}

bool ParamField::sameValue(float a, float b) {
    const float scale = std::max(std::fabs(a), std::fabs(b));
    return std::fabs(a - b) <= 2e-5f * scale + 1e-12f;
}

void ParamField::setAngleUnit(AngleUnit u) {
    if (u == m_unit) {
        return;
    }
    const std::optional<float> typed = typedValue();
    m_unit = u;
    if (m_state == State::Edited && typed) {
        setText(formatValue(static_cast<double>(*typed) * factor()));
    } else if (m_inForce && m_state != State::Invalid) {
        showValue(*m_inForce);
    }
    updateToolTip();
}

void ParamField::showValue(float value) {
    // A value converted to degrees is shown to 3 significant digits (4.98 deg, not 4.98473);
    // the text shown stands for the value in force until the user types (no false "edited").
    const double shown = static_cast<double>(value) * factor();
    m_shownText = factor() != 1.0 ? QString::number(shown, 'g', 3) : formatValue(shown);
    m_shownValue = value;
    setText(m_shownText);
    setCursorPosition(0);
}

bool ParamField::showsInForce() const {
    return m_inForce && sameValue(m_shownValue, *m_inForce) && !m_shownText.isEmpty() && text() == m_shownText;
}

std::optional<float> ParamField::typedValue() const {
    double v = 0.0;
    if (!parseValue(text(), &v)) {
        return std::nullopt;
    }
    const auto si = static_cast<float>(v / factor());
    if (protocol::validateValue(m_info, si) != protocol::ParamStatus::Ok) {
        return std::nullopt;
    }
    return si;
}

bool ParamField::hasEdit() const {
    if (m_state == State::Pending) {
        return false;
    }
    if (showsInForce()) {
        return false;
    }
    const std::optional<float> v = typedValue();
    if (!v) {
        return false;
    }
    return !m_inForce || !sameValue(*v, *m_inForce);
}

void ParamField::onTextEdited() {
    m_refusal.clear();
    double v = 0.0;
    if (!parseValue(text(), &v)) {
        m_invalidReason = text().trimmed().isEmpty() ? tr("empty")
                                                     : tr("not a number");
        setState(State::Invalid);
        return;
    }
    const auto si = static_cast<float>(v / factor());
    const protocol::ParamStatus st = protocol::validateValue(m_info, si);
    if (st == protocol::ParamStatus::OutOfRange) {
        m_invalidReason = tr("out of range %1").arg(rangeText(m_info, m_unit));
        setState(State::Invalid);
        return;
    }
    if (st == protocol::ParamStatus::NotIntegral) {
        m_invalidReason = tr("must be a whole number");
        setState(State::Invalid);
        return;
    }
    if (st != protocol::ParamStatus::Ok) {
        m_invalidReason = tr("not a finite number");
        setState(State::Invalid);
        return;
    }
    m_invalidReason.clear();
    setState((m_inForce && sameValue(si, *m_inForce)) || showsInForce() ? State::Applied : State::Edited);
}

void ParamField::setInForce(float value) {
    m_inForce = value;
    switch (m_state) {
    case State::Edited:
    case State::Invalid:
        updateToolTip();
        return; // the user's text stays
    case State::Pending:
        if (m_pendingValue && sameValue(*m_pendingValue, value)) {
            showValue(value);
            m_pendingValue.reset();
            setState(State::Applied);
        } else {
            updateToolTip();
        }
        return;
    case State::Unknown:
    case State::Applied:
    case State::Refused:
        break;
    }
    showValue(value);
    if (m_state == State::Unknown) {
        setState(State::Applied);
    } else {
        updateToolTip();
    }
}

void ParamField::propose(float value) {
    m_refusal.clear();
    m_invalidReason.clear();
    showValue(value);
    if (protocol::validateValue(m_info, value) != protocol::ParamStatus::Ok) {
        m_invalidReason = tr("out of range %1").arg(rangeText(m_info, m_unit));
        setState(State::Invalid);
        return;
    }
    setState(m_inForce && sameValue(value, *m_inForce) ? State::Applied : State::Edited);
}

void ParamField::revert() {
    m_refusal.clear();
    m_invalidReason.clear();
    m_pendingValue.reset();
    if (m_inForce) {
        showValue(*m_inForce);
        setState(State::Applied);
    } else {
        clear();
        setState(State::Unknown);
    }
}

void ParamField::markPending() {
    m_pendingValue = typedValue();
    m_refusal.clear();
    setState(State::Pending);
}

void ParamField::applyResult(const links::ParamResult& result) {
    if (result.haveInForce) {
        m_inForce = result.inForce;
    }
    m_pendingValue.reset();
    if (result.ok() && result.haveInForce && sameValue(result.inForce, result.requested)) {
        m_refusal.clear();
        showValue(result.inForce);
        setState(State::Applied);
        return;
    }
    // Refused (or the readback differs): the value in force stays, with the reason.
    m_refusal = result.error.isEmpty()
                    ? (result.haveInForce ? tr("readback %1 differs from the request")
                                                .arg(formatValue(static_cast<double>(result.inForce) * factor()))
                                          : tr("no readback"))
                    : result.error;
    if (m_inForce) {
        showValue(*m_inForce);
    }
    setState(State::Refused);
}

void ParamField::markTimedOut(const QString& message) {
    m_pendingValue.reset();
    m_refusal = message;
    setState(State::Edited);
}

void ParamField::setState(State s) {
    const bool changed = s != m_state;
    m_state = s;
    setProperty("fieldState", QString::fromLatin1(stateName(s)));
    style()->unpolish(this);
    style()->polish(this);
    updateToolTip();
    if (changed) {
        emit fieldStateChanged(s);
    }
}

void ParamField::updateToolTip() {
    const ParamWords words = paramWords(m_info.id);
    QString tip = QStringLiteral("<b>%1</b><br>%2%3<br><small>%4</small><br>%5")
                      .arg(paramLabel(m_info.id, QString::fromLatin1(m_info.name), displayUnit()).toHtmlEscaped(),
                           words.sentence.toHtmlEscaped(),
                           words.equation.isEmpty() ? QString() : QStringLiteral(" (%1)").arg(words.equation.toHtmlEscaped()),
                           QString::fromLatin1(m_info.description).toHtmlEscaped(),
                           tr("range: %1").arg(rangeText(m_info, m_unit)).toHtmlEscaped());
    if (!words.anchor.isEmpty()) {
        tip += tr("<br><i>Click the ? next to the name for the guide (F1).</i>");
    }
    if ((m_info.flags & protocol::param_flag::kInteger) != 0) {
        tip += tr("<br>whole numbers only");
    }
    if ((m_info.flags & protocol::param_flag::kRequiresDisarmed) != 0) {
        tip += tr("<br>can only change while disarmed");
    }
    tip += tr("<br>in force: %1")
               .arg(m_inForce ? formatValue(static_cast<double>(*m_inForce) * factor())
                              : tr("unknown"));
    switch (m_state) {
    case State::Edited:
        tip += tr("<br><i>edited, not applied yet</i>");
        break;
    case State::Invalid:
        tip += tr("<br><span style='color:#b71c1c'>invalid: %1</span>")
                   .arg(m_invalidReason.toHtmlEscaped());
        break;
    case State::Pending:
        tip += tr("<br><i>sent, waiting for the readback</i>");
        break;
    case State::Refused:
        tip += tr("<br><span style='color:#b71c1c'>refused: %1</span>")
                   .arg(m_refusal.toHtmlEscaped());
        break;
    case State::Unknown:
    case State::Applied:
        break;
    }
    if (m_state == State::Edited && !m_refusal.isEmpty()) {
        tip += QStringLiteral("<br><span style='color:#b71c1c'>%1</span>").arg(m_refusal.toHtmlEscaped());
    }
    setToolTip(tip);
}

} // namespace rwp::ui
