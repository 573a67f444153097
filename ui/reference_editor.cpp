#include "ui/reference_editor.hpp"

#include "core/protocol/reference_schedule.hpp"

#include <QCheckBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <cmath>

namespace rwp::ui {

namespace {

constexpr double kPreviewSeconds = 12.0;

QLineEdit* numberEdit(QWidget* parent, const QString& tip) {
    auto* e = new QLineEdit(parent);
    e->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    e->setToolTip(tip);
    e->setMinimumWidth(60);
    return e;
}

bool cellValue(const QTableWidget* t, int row, int col, double* v) {
    const QTableWidgetItem* it = t->item(row, col);
    return it != nullptr && parseValue(it->text(), v);
}

void markInvalid(QLineEdit* e, bool invalid) {
    e->setProperty("fieldState", invalid ? QStringLiteral("invalid") : QStringLiteral("applied"));
    e->setStyleSheet(invalid ? QStringLiteral("background:#ffd6d6;") : QString());
}

} // namespace

ReferenceEditor::ReferenceEditor(QWidget* parent) : QGroupBox(tr("Reference alpha_ref"), parent) {
    setObjectName(QStringLiteral("referenceEditor"));
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(8, 8, 8, 6);
    outer->setSpacing(4);

    // Send and what the board says of the program, at the top of the group (issue 23: at its
    // bottom they were a long scroll away); the dock's top row has a second Send.
    auto* sendRow = new QHBoxLayout;
    m_message = new QLabel(this);
    m_message->setObjectName(QStringLiteral("referenceMessage"));
    m_message->setWordWrap(true);
    m_send = new QPushButton(tr("Send reference"), this);
    m_send->setObjectName(QStringLiteral("sendReference"));
    m_send->setToolTip(tr("Start this program now (t = 0 at the tick it takes effect)"));
    sendRow->addWidget(m_send);
    sendRow->addWidget(m_message, 1);
    outer->addLayout(sendRow);
    connect(m_send, &QPushButton::clicked, this, [this] { (void)send(); });

    auto* modes = new QHBoxLayout;
    m_listMode = new QRadioButton(tr("Pulse list"), this);
    m_listMode->setObjectName(QStringLiteral("referenceList"));
    m_periodicMode = new QRadioButton(tr("Periodic"), this);
    m_periodicMode->setObjectName(QStringLiteral("referencePeriodic"));
    m_periodicMode->setChecked(true);
    modes->addWidget(m_listMode);
    modes->addWidget(m_periodicMode);
    modes->addStretch(1);
    outer->addLayout(modes);

    // Pulse list page.
    m_listPage = new QWidget(this);
    auto* listLayout = new QVBoxLayout(m_listPage);
    listLayout->setContentsMargins(0, 0, 0, 0);
    m_table = new QTableWidget(0, 3, m_listPage);
    m_table->setObjectName(QStringLiteral("pulseTable"));
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_table->verticalHeader()->setDefaultSectionSize(22);
    m_table->setMinimumHeight(110);
    m_table->setMaximumHeight(150);
    m_table->setToolTip(tr("Pulses of alpha_ref; overlapping pulses add up (at most %1)")
                            .arg(protocol::kMaxPulses));
    listLayout->addWidget(m_table);
    auto* rowButtons = new QHBoxLayout;
    auto* add = new QPushButton(tr("Add"), m_listPage);
    auto* remove = new QPushButton(tr("Remove"), m_listPage);
    auto* paper = new QPushButton(tr("Paper pulses"), m_listPage);
    paper->setToolTip(tr("+0.14, -0.14, +0.14, -0.14 rad at 2, 4, 6, 8 s, 0.2 s wide"));
    rowButtons->addWidget(add);
    rowButtons->addWidget(remove);
    rowButtons->addStretch(1);
    rowButtons->addWidget(paper);
    listLayout->addLayout(rowButtons);
    outer->addWidget(m_listPage);
    connect(add, &QPushButton::clicked, this, [this] {
        double lastEnd = 1.0;
        for (int r = 0; r < m_table->rowCount(); ++r) {
            double s = 0.0;
            double w = 0.0;
            if (cellValue(m_table, r, 0, &s) && cellValue(m_table, r, 1, &w)) {
                lastEnd = std::max(lastEnd, s + w);
            }
        }
        addRow(std::ceil(lastEnd + 1.0), 0.2, 0.1);
        onEdited();
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        const int r = m_table->currentRow() >= 0 ? m_table->currentRow() : m_table->rowCount() - 1;
        if (r >= 0) {
            m_table->removeRow(r);
            onEdited();
        }
    });
    connect(paper, &QPushButton::clicked, this,
            [this] { setProgram(links::ReferenceProgram::paperPulses()); });
    connect(m_table, &QTableWidget::itemChanged, this, [this] {
        if (!m_updating) {
            onEdited();
        }
    });

    // Periodic page.
    m_periodicPage = new QWidget(this);
    auto* form = new QFormLayout(m_periodicPage);
    form->setContentsMargins(0, 0, 0, 0);
    form->setVerticalSpacing(3);
    m_pStart = numberEdit(m_periodicPage, tr("First pulse [s], 0 ... 3600"));
    m_pPeriod = numberEdit(m_periodicPage, tr("Period [s], > width"));
    m_pWidth = numberEdit(m_periodicPage, tr("Pulse width [s], > 0"));
    m_pAmplitude = numberEdit(m_periodicPage, tr("Amplitude, |a| <= 0.5 rad"));
    m_pAlternate = new QCheckBox(tr("alternate sign"), m_periodicPage);
    m_pCount = new QSpinBox(m_periodicPage);
    m_pCount->setRange(0, 65535);
    m_pCount->setSpecialValueText(tr("unbounded"));
    m_pAmplitudeLabel = new QLabel(m_periodicPage);
    auto* row1 = new QHBoxLayout;
    row1->addWidget(m_pStart);
    row1->addWidget(new QLabel(tr("every [s]"), m_periodicPage));
    row1->addWidget(m_pPeriod);
    form->addRow(tr("start [s]"), row1);
    auto* row2 = new QHBoxLayout;
    row2->addWidget(m_pWidth);
    row2->addWidget(m_pAmplitudeLabel);
    row2->addWidget(m_pAmplitude);
    form->addRow(tr("width [s]"), row2);
    auto* row3 = new QHBoxLayout;
    row3->addWidget(m_pAlternate);
    row3->addStretch(1);
    row3->addWidget(new QLabel(tr("count"), m_periodicPage));
    row3->addWidget(m_pCount);
    form->addRow(QString(), row3);
    outer->addWidget(m_periodicPage);
    for (QLineEdit* e : {m_pStart, m_pPeriod, m_pWidth, m_pAmplitude}) {
        connect(e, &QLineEdit::textEdited, this, &ReferenceEditor::onEdited);
    }
    connect(m_pAlternate, &QCheckBox::toggled, this, &ReferenceEditor::onEdited);
    connect(m_pCount, &QSpinBox::valueChanged, this, &ReferenceEditor::onEdited);
    connect(m_periodicMode, &QRadioButton::toggled, this, &ReferenceEditor::onEdited);

    // Preview.
    m_preview = new QCustomPlot(this);
    m_preview->setObjectName(QStringLiteral("referencePreview"));
    m_preview->setMinimumHeight(130); // the rotated "alpha_ref [rad]" fits (issue 23: it was cut at 90 px)
    m_preview->setMaximumHeight(110);
    m_preview->addGraph();
    m_preview->graph(0)->setPen(QPen(QColor(0xd3, 0x5c, 0x00), 1.5));
    m_preview->xAxis->setRange(0.0, kPreviewSeconds);
    m_preview->xAxis->setLabel(tr("t [s] from Send"));
    QFont small = font();
    small.setPointSizeF(small.pointSizeF() * 0.85);
    m_preview->xAxis->setTickLabelFont(small);
    m_preview->yAxis->setTickLabelFont(small);
    m_preview->xAxis->setLabelFont(small);
    m_preview->yAxis->setLabelFont(small);
    m_preview->axisRect()->setAutoMargins(QCP::msLeft | QCP::msBottom);
    m_preview->axisRect()->setMargins(QMargins(0, 6, 8, 0));
    outer->addWidget(m_preview);


    setProgram(links::ReferenceProgram::paperPeriodic());
    setAngleUnit(AngleUnit::Radian);
}

void ReferenceEditor::setLink(links::Link* link) {
    if (m_conn) {
        disconnect(m_conn);
    }
    if (m_samplesConn) {
        disconnect(m_samplesConn);
    }
    m_link = link;
    m_request = 0;
    m_run = Run::None;
    m_runText.clear();
    m_since = -1.0;
    m_lastT = -1.0;
    m_lastFlag = false;
    setMessage(QString(), QString());
    if (link != nullptr) {
        m_conn = connect(link, &links::Link::commandFinished, this,
                         &ReferenceEditor::onCommandFinished);
        m_samplesConn = connect(link, &links::Link::samplesReady, this, &ReferenceEditor::onSamples);
    }
    onEdited();
}

void ReferenceEditor::addRow(double start, double width, double amplitudeRad) {
    const bool was = m_updating;
    m_updating = true;
    const int r = m_table->rowCount();
    m_table->insertRow(r);
    m_table->setItem(r, 0, new QTableWidgetItem(formatValue(start)));
    m_table->setItem(r, 1, new QTableWidgetItem(formatValue(width)));
    m_table->setItem(r, 2, new QTableWidgetItem(formatValue(amplitudeRad * angleFactor(m_unit))));
    for (int c = 0; c < 3; ++c) {
        m_table->item(r, c)->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    }
    m_updating = was;
}

void ReferenceEditor::setAngleUnit(AngleUnit u) {
    links::ReferenceProgram p;
    const bool valid = program(&p);
    m_unit = u;
    m_table->setHorizontalHeaderLabels(
        {tr("start [s]"), tr("width [s]"),
         tr("amplitude [%1]").arg(angleName(u))});
    m_pAmplitudeLabel->setText(tr("amplitude [%1]").arg(angleName(u)));
    m_preview->yAxis->setLabel(QStringLiteral("alpha_ref [%1]").arg(angleName(u)));
    if (valid) {
        setProgram(p);
    } else {
        updatePreview();
    }
}

bool ReferenceEditor::program(links::ReferenceProgram* out, QString* error) const {
    links::ReferenceProgram p;
    const double f = angleFactor(m_unit);
    auto fail = [&](const QString& e) {
        if (error != nullptr) {
            *error = e;
        }
        return false;
    };
    if (m_periodicMode->isChecked()) {
        double s = 0.0;
        double per = 0.0;
        double w = 0.0;
        double a = 0.0;
        if (!parseValue(m_pStart->text(), &s)) return fail(tr("start is not a number"));
        if (!parseValue(m_pPeriod->text(), &per)) return fail(tr("period is not a number"));
        if (!parseValue(m_pWidth->text(), &w)) return fail(tr("width is not a number"));
        if (!parseValue(m_pAmplitude->text(), &a)) return fail(tr("amplitude is not a number"));
        p.periodicEnabled = true;
        p.periodicAlternate = m_pAlternate->isChecked();
        p.periodicCount = static_cast<std::uint16_t>(m_pCount->value());
        p.periodicStart = static_cast<float>(s);
        p.periodicPeriod = static_cast<float>(per);
        p.periodicWidth = static_cast<float>(w);
        p.periodicAmplitude = static_cast<float>(a / f);
    } else {
        if (m_table->rowCount() > protocol::kMaxPulses) {
            return fail(tr("at most %1 pulses").arg(protocol::kMaxPulses));
        }
        for (int r = 0; r < m_table->rowCount(); ++r) {
            double s = 0.0;
            double w = 0.0;
            double a = 0.0;
            if (!cellValue(m_table, r, 0, &s) || !cellValue(m_table, r, 1, &w) ||
                !cellValue(m_table, r, 2, &a)) {
                return fail(tr("row %1: not a number").arg(r + 1));
            }
            p.pulses.push_back(protocol::Pulse{static_cast<float>(s), static_cast<float>(w),
                                               static_cast<float>(a / f)});
        }
    }
    const protocol::ReferenceProgramMsg msg = p.toMessage();
    if (protocol::validateReferenceProgram(msg) != protocol::CommandResult::Ok) {
        // Name the first rule that fails, in the editor's words.
        if (p.periodicEnabled) {
            if (!(p.periodicWidth > 0.0f)) return fail(tr("width must be > 0"));
            if (!(p.periodicPeriod > p.periodicWidth)) return fail(tr("period must be > width"));
            if (std::fabs(p.periodicAmplitude) > protocol::kMaxReferenceAmplitude)
                return fail(tr("|amplitude| must be <= %1 %2")
                                .arg(formatValue(static_cast<double>(protocol::kMaxReferenceAmplitude) * f), angleName(m_unit)));
        } else {
            for (int i = 0; i < p.pulses.size(); ++i) {
                const protocol::Pulse& q = p.pulses[i];
                if (!(q.width > 0.0f)) return fail(tr("row %1: width must be > 0").arg(i + 1));
                if (std::fabs(q.amplitude) > protocol::kMaxReferenceAmplitude)
                    return fail(tr("row %1: |amplitude| must be <= %2 %3").arg(i + 1)
                                    .arg(formatValue(static_cast<double>(protocol::kMaxReferenceAmplitude) * f), angleName(m_unit)));
            }
        }
        return fail(tr("times must be within 0 ... %1 s").arg(static_cast<double>(protocol::kMaxReferenceTime)));
    }
    if (out != nullptr) {
        *out = p;
    }
    return true;
}

void ReferenceEditor::setProgram(const links::ReferenceProgram& p) {
    m_updating = true;
    m_table->setRowCount(0);
    for (const protocol::Pulse& q : p.pulses) {
        addRow(static_cast<double>(q.start), static_cast<double>(q.width), static_cast<double>(q.amplitude));
    }
    const double f = angleFactor(m_unit);
    const bool periodic = p.periodicEnabled;
    const links::ReferenceProgram def = links::ReferenceProgram::paperPeriodic();
    const links::ReferenceProgram& src = periodic ? p : def;
    m_pStart->setText(formatValue(static_cast<double>(src.periodicStart)));
    m_pPeriod->setText(formatValue(static_cast<double>(src.periodicPeriod)));
    m_pWidth->setText(formatValue(static_cast<double>(src.periodicWidth)));
    m_pAmplitude->setText(formatValue(static_cast<double>(src.periodicAmplitude) * f));
    m_pAlternate->setChecked(src.periodicAlternate);
    m_pCount->setValue(src.periodicCount);
    m_periodicMode->setChecked(periodic);
    m_listMode->setChecked(!periodic);
    m_updating = false;
    onEdited();
}

double ReferenceEditor::preview(double t) const {
    links::ReferenceProgram p;
    if (!program(&p)) {
        return 0.0;
    }
    protocol::ReferenceSchedule ref; // what the board evaluates
    if (ref.load(p.toMessage()) != protocol::CommandResult::Ok || !(t >= 0.0)) {
        return 0.0;
    }
    return static_cast<double>(ref.value(static_cast<std::uint64_t>(std::llround(t * 1e6))));
}

void ReferenceEditor::onEdited() {
    if (m_updating) {
        return;
    }
    m_listPage->setVisible(m_listMode->isChecked());
    m_periodicPage->setVisible(m_periodicMode->isChecked());
    QString error;
    const bool ok = program(nullptr, &error);
    if (m_periodicMode->isChecked()) {
        double v = 0.0;
        for (QLineEdit* e : {m_pStart, m_pPeriod, m_pWidth, m_pAmplitude}) {
            markInvalid(e, !parseValue(e->text(), &v));
        }
    }
    const bool canSend = ok && !(m_link == nullptr) && m_link->kind() != links::LinkKind::Replay && m_request == 0;
    if (canSend != m_send->isEnabled()) {
        m_send->setEnabled(canSend);
        emit sendEnabledChanged(canSend);
    }
    if (!ok) {
        setMessage(error, QStringLiteral("color:#b71c1c;"));
    } else if (m_request == 0) {
        showRunText();
    }
    updatePreview();
}

void ReferenceEditor::updatePreview() {
    links::ReferenceProgram p;
    QVector<double> t;
    QVector<double> v;
    const double f = angleFactor(m_unit);
    if (program(&p)) {
        protocol::ReferenceSchedule ref; // what the board evaluates
        if (ref.load(p.toMessage()) == protocol::CommandResult::Ok) {
            constexpr int kN = 1200;
            t.reserve(kN + 1);
            v.reserve(kN + 1);
            for (int i = 0; i <= kN; ++i) {
                const double ti = kPreviewSeconds * static_cast<double>(i) / kN;
                t.push_back(ti);
                v.push_back(static_cast<double>(ref.value(static_cast<std::uint64_t>(std::llround(ti * 1e6)))) * f);
            }
        }
    }
    m_preview->graph(0)->setData(t, v, true);
    m_preview->graph(0)->rescaleValueAxis(false, false);
    const QCPRange r = m_preview->yAxis->range();
    const double m = std::max({std::fabs(r.lower), std::fabs(r.upper), 0.05 * f});
    m_preview->yAxis->setRange(-1.2 * m, 1.2 * m);
    m_preview->replot();
}

bool ReferenceEditor::send() {
    links::ReferenceProgram p;
    QString error;
    if (!program(&p, &error)) {
        setMessage(error, QStringLiteral("color:#b71c1c;"));
        return false;
    }
    if ((m_link == nullptr) || m_link->kind() == links::LinkKind::Replay) {
        setMessage(m_link == nullptr ? tr("not connected") : tr("a recording takes no commands"),
                   QStringLiteral("color:#b71c1c;"));
        return false;
    }
    m_request = m_link->setReference(p);
    m_send->setEnabled(false);
    emit sendEnabledChanged(false);
    setMessage(tr("sent..."), QString());
    return true;
}

void ReferenceEditor::onCommandFinished(std::uint32_t id, const links::CommandOutcome& o) {
    if (o.command != links::Command::SetReference) {
        return;
    }
    if (id != m_request || m_request == 0) {
        // a program sent by someone else (Apply all goes through send(); an experiment does
        // not): it replaces the one this editor sent, and the state follows it
        if (o.ok()) {
            startWatching(o.at_s);
            if (m_request == 0) {
                showRunText();
            }
        }
        return;
    }
    m_request = 0;
    const bool ok = o.ok();
    if (ok) {
        startWatching(o.at_s);
    }
    onEdited();
    if (ok) {
        showRunText();
    } else {
        setMessage(tr("refused: %1").arg(o.message), QStringLiteral("color:#b71c1c;"));
    }
    emit sent(ok, m_message->text());
}

void ReferenceEditor::startWatching(double at_s) {
    m_since = at_s;
    m_run = Run::Running;
    m_runText = at_s >= 0.0 ? tr("running since t = %1 s").arg(at_s, 0, 'f', 3) : tr("running");
    // samples from the program's first tick may have come before the ack did
    if (at_s >= 0.0 && m_lastT > at_s && !m_lastFlag) {
        m_run = Run::Ended;
        m_runText = tr("ended by t = %1 s (started at t = %2 s)").arg(m_lastT, 0, 'f', 3).arg(at_s, 0, 'f', 3);
    }
}

void ReferenceEditor::onSamples(const recording::SampleBatch& batch) {
    for (const recording::Sample& s : batch) {
        m_lastT = s.t_s;
        m_lastFlag = s.referenceActive;
        if (m_run != Run::Running || (m_since >= 0.0 && s.t_s < m_since)) {
            continue; // before the program took effect the flag is the previous program's
        }
        if (!s.referenceActive) {
            m_run = Run::Ended;
            m_runText = m_since >= 0.0 ? tr("ended at t = %1 s (started at t = %2 s); Send reference runs it again")
                                             .arg(s.t_s, 0, 'f', 3)
                                             .arg(m_since, 0, 'f', 3)
                                       : tr("ended at t = %1 s; Send reference runs it again").arg(s.t_s, 0, 'f', 3);
            if (m_request == 0) {
                showRunText();
            }
            emit programEnded(s.t_s, m_runText);
        }
    }
}

void ReferenceEditor::showRunText() {
    // running: green; ended: the plain text colour (nothing is wrong, but nothing runs)
    setMessage(m_runText, m_run == Run::Running ? QStringLiteral("color:#2e7d32;") : QString());
}

void ReferenceEditor::setMessage(const QString& text, const QString& styleSheet) {
    if (text == m_message->text() && styleSheet == m_message->styleSheet()) {
        return;
    }
    m_message->setText(text);
    m_message->setStyleSheet(styleSheet);
    emit messageChanged(text, styleSheet.contains(QStringLiteral("b71c1c")));
}

} // namespace rwp::ui
