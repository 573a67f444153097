#include "ui/control_panel.hpp"

#include "ui/elided_label.hpp"
#include "ui/language.hpp"

#include "core/design/pendulum_design.hpp"
#include "core/model/paper.hpp"
#include "ui/plain_words.hpp"

#include <QButtonGroup>
#include <QComboBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QRadioButton>
#include <QSettings>
#include <QToolButton>
#include <QVBoxLayout>

#include <cmath>

namespace rwp::ui {

namespace {

using protocol::ParamId;

QLineEdit* weightEdit(QWidget* parent, double v, const QString& tip) {
    auto* e = new QLineEdit(formatValue(v), parent);
    e->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    e->setToolTip(tip);
    e->setMinimumWidth(50);
    return e;
}

} // namespace

ControlPanel::ControlPanel(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("controlPanel"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(6, 4, 6, 6);
    layout->setSpacing(2);

    // Presets.
    auto* presetRow = new QHBoxLayout;
    presetRow->addWidget(new QLabel(tr("Preset"), this));
    m_presetCombo = new QComboBox(this);
    m_presetCombo->setObjectName(QStringLiteral("presetCombo"));
    m_presets = scenarioPresets(currentLanguage());
    for (int i = 0; i < m_presets.size(); ++i) {
        m_presetCombo->addItem(m_presets[i].name);
        m_presetCombo->setItemData(i, m_presets[i].description, Qt::ToolTipRole);
    }
    m_presetCombo->setPlaceholderText(tr("paper scenario..."));
    m_presetCombo->setCurrentIndex(-1);
    auto* load = new QPushButton(tr("Load"), this);
    load->setObjectName(QStringLiteral("loadPreset"));
    load->setToolTip(tr("Fill the fields with the preset (shown as edits; nothing is sent)"));
    auto* applyAllButton = new QPushButton(tr("Apply all"), this);
    applyAllButton->setObjectName(QStringLiteral("applyAll"));
    applyAllButton->setToolTip(tr("Send every edited group, the selected mode and the reference (Ctrl+Return)"));
    presetRow->addWidget(m_presetCombo, 1);
    presetRow->addWidget(load);
    layout->addLayout(presetRow);
    connect(load, &QPushButton::clicked, this, [this] {
        if (m_presetCombo->currentIndex() >= 0) {
            (void)loadPreset(m_presetCombo->currentText());
        }
    });
    connect(applyAllButton, &QPushButton::clicked, this, &ControlPanel::applyAll);
    m_applyAllButton = applyAllButton;

    // The board's own memory of the parameters (SAVE_PARAMS / RESTORE_DEFAULTS).
    auto* storeRow = new QHBoxLayout;
    m_saveButton = new QPushButton(tr("Save to board"), this);
    m_saveButton->setObjectName(QStringLiteral("saveToBoardButton"));
    m_saveButton->setToolTip(tr(
        "Store the values in force on the board, so it starts with them after a power cycle "
        "(only while the motor is off)"));
    m_restoreButton = new QPushButton(tr("Restore defaults"), this);
    m_restoreButton->setObjectName(QStringLiteral("restoreDefaultsButton"));
    m_restoreButton->setToolTip(tr(
        "Put every parameter back to its default now and forget the values saved on the board "
        "(only while the motor is off)"));
    storeRow->addWidget(applyAllButton);
    storeRow->addStretch(1);
    storeRow->addWidget(m_saveButton);
    storeRow->addWidget(m_restoreButton);
    layout->addLayout(storeRow);
    // The reference program: Send and its state on the board, here at the top (issue 23); the
    // editor itself is below the gains.
    auto* refRow = new QHBoxLayout;
    m_sendReferenceTop = new QPushButton(tr("Send reference"), this);
    m_sendReferenceTop->setObjectName(QStringLiteral("sendReferenceTop"));
    m_sendReferenceTop->setToolTip(
        tr("Start the program of the Reference alpha_ref editor (below the gains) now"));
    auto* refState = new ElidedLabel(QString(), this);
    refState->setObjectName(QStringLiteral("referenceStateTop"));
    refState->setElideMode(Qt::ElideRight);
    refState->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    m_referenceStateTop = refState;
    refRow->addWidget(m_sendReferenceTop);
    refRow->addWidget(m_referenceStateTop, 1);
    layout->addLayout(refRow);
    connect(m_saveButton, &QPushButton::clicked, this, [this] { (void)saveToBoard(); });
    connect(m_restoreButton, &QPushButton::clicked, this, [this] { (void)restoreDefaults(); });
    updateStoreButtons();

    auto* legend = new QLabel(
        // one swatch per field state, each with a mark so that it reads without colour
        QStringLiteral("<table cellspacing='3' cellpadding='1'><tr>"
                       "<td bgcolor='#fff3c4' style='border:1px solid #f9a825'>&nbsp;\u270E %1&nbsp;</td>"
                       "<td bgcolor='#e1f0ff' style='border:1px dashed #1565c0'>&nbsp;\u2026 %2&nbsp;</td>"
                       "<td bgcolor='#ffd6d6' style='border:1px solid #c62828'>&nbsp;! %3&nbsp;</td></tr><tr>"
                       "<td bgcolor='#ffffff' style='border:2px solid #c62828'>&nbsp;\u2716 %4&nbsp;</td>"
                       "<td bgcolor='#ffffff' style='border:1px solid #9e9e9e'>&nbsp;%5&nbsp;</td>"
                       "</tr></table>")
            .arg(tr("edited"), tr("waiting"), tr("invalid"), tr("refused"), tr("in force")),
        this);
    legend->setObjectName(QStringLiteral("fieldLegend"));
    QFont lf = legend->font();
    lf.setPointSizeF(lf.pointSizeF() * 0.88);
    legend->setFont(lf);
    layout->addWidget(legend);

    // Mode.
    auto* modeBox = new QGroupBox(tr("Control mode"), this);
    auto* modeLayout = new QVBoxLayout(modeBox);
    modeLayout->setContentsMargins(8, 6, 8, 6);
    modeLayout->setSpacing(2);
    m_modeGroup = new QButtonGroup(this);
    const std::array<protocol::ControlMode, 3> modes = {protocol::ControlMode::LqrOnly,
                                                        protocol::ControlMode::LqrContinuousCbf,
                                                        protocol::ControlMode::LqrDiscreteCbf};
    auto* modeRow = new QHBoxLayout;
    for (std::size_t i = 0; i < modes.size(); ++i) {
        const QString text = i == 0 ? tr("LQR only")
                             : i == 1 ? tr("+ continuous CBF")
                                      : tr("+ discrete CBF");
        auto* b = new QRadioButton(text, modeBox);
        b->setObjectName(QStringLiteral("mode%1").arg(i));
        b->setToolTip(tr("%1 (Alt+%2): switches at once while running").arg(modeText(modes[i])).arg(i + 1));
        m_modeGroup->addButton(b, static_cast<int>(i));
        m_modeButtons[i] = b;
        modeRow->addWidget(b);
    }
    modeRow->addStretch(1);
    modeLayout->addLayout(modeRow);
    m_modeLabel = new QLabel(tr("in force: unknown"), modeBox);
    m_modeLabel->setObjectName(QStringLiteral("modeLabel"));
    modeLayout->addWidget(m_modeLabel);
    layout->addWidget(modeBox);
    connect(m_modeGroup, &QButtonGroup::idClicked, this, [this](int id) {
        (void)requestMode(static_cast<protocol::ControlMode>(id));
    });

    // Safety filter.
    m_cbf = new ParamGroupBox(tr("Safety filter (CBF)"),
                              {ParamId::CbfForm, ParamId::Gamma, ParamId::C1, ParamId::C2,
                               ParamId::AlphaMax, ParamId::GammaD, ParamId::CbfP1,
                               ParamId::ModelError, ParamId::CbfStartDelay},
                              this);
    m_cbf->setObjectName(QStringLiteral("cbfGroup"));
    layout->addWidget(m_cbf);

    // Velocity estimator and measurement-robust barrier (issue 11).
    m_estimator = new ParamGroupBox(tr("Velocity estimator"),
                                    {ParamId::Estimator, ParamId::RobustCbf, ParamId::RobustK},
                                    this);
    m_estimator->setObjectName(QStringLiteral("estimatorGroup"));
    layout->addWidget(m_estimator);

    // Gains.
    m_gains = new ParamGroupBox(tr("Gains"),
                                {ParamId::K1, ParamId::K2, ParamId::K3, ParamId::KRef, ParamId::Kd1,
                                 ParamId::Kd2, ParamId::Kd3, ParamId::KdRef},
                                this);
    m_gains->setObjectName(QStringLiteral("gainsGroup"));
    m_gains->form()->insertRow(0, buildGainDesigner());
    layout->addWidget(m_gains);

    // Reference.
    m_reference = new ReferenceEditor(this);
    layout->addWidget(m_reference);
    connect(m_sendReferenceTop, &QPushButton::clicked, m_reference, [this] { (void)m_reference->send(); });
    connect(m_reference, &ReferenceEditor::sendEnabledChanged, m_sendReferenceTop, &QPushButton::setEnabled);
    m_sendReferenceTop->setEnabled(m_reference->sendButton()->isEnabled());
    connect(m_reference, &ReferenceEditor::programEnded, this, [this](double, const QString& text) {
        emit message(QStringLiteral("%1: %2").arg(m_reference->title(), text), false);
    });
    // the top line follows the editor's state line, whatever set it
    connect(m_reference, &ReferenceEditor::messageChanged, this, [this](const QString& text, bool error) {
        m_referenceStateTop->setText(text);
        m_referenceStateTop->setStyleSheet(error ? QStringLiteral("color:#b71c1c;") : QString());
    });

    // Timing.
    m_timing = new ParamGroupBox(tr("Timing"),
                                 {ParamId::ControlPeriod, ParamId::Ts, ParamId::TelemetryDecimation},
                                 this);
    m_timing->setObjectName(QStringLiteral("timingGroup"));
    layout->addWidget(m_timing);

    // Advanced (folded).
    auto* advToggle = new QToolButton(this);
    advToggle->setText(tr("Limits and QP"));
    advToggle->setCheckable(true);
    advToggle->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    advToggle->setArrowType(Qt::RightArrow);
    advToggle->setAutoRaise(true);
    layout->addWidget(advToggle);
    m_advanced = new ParamGroupBox(tr("Limits and QP"),
                                   {ParamId::UMax, ParamId::DeadZoneComp, ParamId::FallenAlpha,
                                    ParamId::WheelOverspeed, ParamId::LinkTimeout,
                                    ParamId::QpMaxIterations, ParamId::QpTolerance},
                                   this);
    m_advanced->setObjectName(QStringLiteral("advancedGroup"));
    m_advanced->setVisible(false);
    layout->addWidget(m_advanced);
    connect(advToggle, &QToolButton::toggled, this, [this, advToggle](bool on) {
        m_advanced->setVisible(on);
        advToggle->setArrowType(on ? Qt::DownArrow : Qt::RightArrow);
    });
    layout->addStretch(1);

    for (ParamGroupBox* g : {m_cbf, m_estimator, m_gains, m_timing, m_advanced}) {
        connect(g, &ParamGroupBox::helpRequested, this, &ControlPanel::helpRequested);
        connect(g, &ParamGroupBox::applyFinished, this, [this, g](bool ok, const QString& text) {
            emit message(QStringLiteral("%1: %2").arg(g->title(), text), !ok);
        });
    }
    updateModeButtons();
}

QWidget* ControlPanel::buildGainDesigner() {
    auto* w = new QWidget(this);
    auto* v = new QVBoxLayout(w);
    v->setContentsMargins(0, 0, 0, 4);
    v->setSpacing(2);
    auto* choice = new QHBoxLayout;
    m_gainsPrinted = new QRadioButton(tr("as printed (eqs. 30, 35)"), w);
    m_gainsPrinted->setObjectName(QStringLiteral("gainsPrinted"));
    m_gainsDesigned = new QRadioButton(tr("designed from Q, R"), w);
    m_gainsDesigned->setObjectName(QStringLiteral("gainsDesigned"));
    m_gainsPrinted->setChecked(true);
    choice->addWidget(m_gainsPrinted);
    choice->addWidget(m_gainsDesigned);
    choice->addStretch(1);
    v->addLayout(choice);

    auto* grid = new QGridLayout;
    grid->setHorizontalSpacing(4);
    grid->setVerticalSpacing(2);
    namespace p = model::paper;
    // column heads: which state each diagonal weight of Q belongs to, and R for the input
    const QString heads[] = {tr("alpha"), tr("alpha_dot"), tr("theta_dot"), tr("input R")};
    for (int i = 0; i < 4; ++i) {
        auto* head = new QLabel(heads[i], w);
        head->setObjectName(QStringLiteral("designHead%1").arg(i));
        head->setAlignment(Qt::AlignCenter);
        head->setStyleSheet(QStringLiteral("QLabel { color:#5a646e; font-size:small; }"));
        grid->addWidget(head, 0, i + 1);
    }
    auto* qLabel = new QLabel(tr("continuous Q, R"), w);
    qLabel->setToolTip(tr("LQR weights of the continuous design (eq. 29): larger Q entries hold that state closer to 0, larger R uses less input"));
    auto* qdLabel = new QLabel(tr("discrete Qd, Rd"), w);
    qdLabel->setToolTip(tr("LQR weights of the discrete design at Ts (eq. 34)"));
    grid->addWidget(qLabel, 1, 0);
    grid->addWidget(qdLabel, 2, 0);
    const char* names[] = {"Q11 (alpha)", "Q22 (alpha_dot)", "Q33 (theta_dot)", "R"};
    for (int i = 0; i < 4; ++i) {
        const double q = i < 3 ? p::kQ[i] : p::kR;
        const double qd = i < 3 ? p::kQd[i] : p::kRd;
        m_q[static_cast<std::size_t>(i)] = weightEdit(w, q, tr("continuous %1, eq. (29); > 0").arg(QString::fromLatin1(names[i])));
        m_qd[static_cast<std::size_t>(i)] = weightEdit(w, qd, tr("discrete %1, eq. (34); > 0").arg(QString::fromLatin1(names[i])));
        m_q[static_cast<std::size_t>(i)]->setObjectName(QStringLiteral("designQ%1").arg(i));
        m_qd[static_cast<std::size_t>(i)]->setObjectName(QStringLiteral("designQd%1").arg(i));
        grid->addWidget(m_q[static_cast<std::size_t>(i)], 1, i + 1);
        grid->addWidget(m_qd[static_cast<std::size_t>(i)], 2, i + 1);
    }
    v->addLayout(grid);
    auto* row = new QHBoxLayout;
    m_designLabel = new QLabel(w);
    m_designLabel->setObjectName(QStringLiteral("designLabel"));
    m_designLabel->setWordWrap(true);
    m_designLabel->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* design = new QPushButton(tr("Fill gains"), w);
    design->setObjectName(QStringLiteral("designGains"));
    design->setToolTip(tr("Compute K (CARE) and K_d (DARE at Ts) from the weights, or take the printed gains, and show them as edits"));
    row->addWidget(m_designLabel, 1);
    row->addWidget(design, 0, Qt::AlignTop);
    v->addLayout(row);
    auto enableWeights = [this] {
        for (QLineEdit* e : m_q) e->setEnabled(m_gainsDesigned->isChecked());
        for (QLineEdit* e : m_qd) e->setEnabled(m_gainsDesigned->isChecked());
    };
    connect(m_gainsDesigned, &QRadioButton::toggled, this, enableWeights);
    enableWeights();
    connect(design, &QPushButton::clicked, this, [this] { (void)designGains(); });
    return w;
}

bool ControlPanel::designGains() {
    Eigen::RowVector3d K;
    Eigen::RowVector3d Kd;
    if (m_gainsPrinted->isChecked()) {
        K = design::paperK();
        Kd = design::paperKd();
    } else {
        design::PendulumDesignInputs in;
        double q[4];
        double qd[4];
        for (int i = 0; i < 4; ++i) {
            if (!parseValue(m_q[static_cast<std::size_t>(i)]->text(), &q[i]) || !(q[i] > 0.0) ||
                !parseValue(m_qd[static_cast<std::size_t>(i)]->text(), &qd[i]) || !(qd[i] > 0.0)) {
                m_designLabel->setText(QStringLiteral("<span style='color:#b71c1c'>%1</span>")
                                           .arg(tr("weights must be numbers > 0").toHtmlEscaped()));
                return false;
            }
        }
        in.Q = Eigen::Vector3d(q[0], q[1], q[2]).asDiagonal();
        in.R = q[3];
        in.Qd = Eigen::Vector3d(qd[0], qd[1], qd[2]).asDiagonal();
        in.Rd = qd[3];
        const ParamField* ts = field(ParamId::Ts);
        const std::optional<float> tsTyped = ts != nullptr ? ts->typedValue() : std::nullopt;
        in.Ts = tsTyped ? static_cast<double>(*tsTyped) : static_cast<double>(valueInForce(ParamId::Ts));
        try {
            const design::PendulumDesign d = design::designPendulum(in);
            K = d.K;
            Kd = d.Kd;
        } catch (const std::exception& e) {
            m_designLabel->setText(QStringLiteral("<span style='color:#b71c1c'>%1</span>")
                                       .arg(tr("design failed: %1").arg(QString::fromUtf8(e.what())).toHtmlEscaped()));
            return false;
        }
    }
    const ParamId ids[] = {ParamId::K1, ParamId::K2, ParamId::K3};
    const ParamId dids[] = {ParamId::Kd1, ParamId::Kd2, ParamId::Kd3};
    for (int i = 0; i < 3; ++i) {
        field(ids[i])->propose(static_cast<float>(K(i)));
        field(dids[i])->propose(static_cast<float>(Kd(i)));
    }
    field(ParamId::KRef)->propose(static_cast<float>(K(0)));   // eq. (31): k1 = K1
    field(ParamId::KdRef)->propose(static_cast<float>(Kd(0))); // eq. (36): kd1 = Kd1
    m_designLabel->setText(QStringLiteral("K = [%1, %2, %3]<br>K<sub>d</sub> = [%4, %5, %6]")
                               .arg(K(0), 0, 'f', 4).arg(K(1), 0, 'f', 4).arg(K(2), 0, 'f', 4)
                               .arg(Kd(0), 0, 'f', 4).arg(Kd(1), 0, 'f', 4).arg(Kd(2), 0, 'f', 4));
    return true;
}

void ControlPanel::setLink(links::Link* link) {
    for (const QMetaObject::Connection& c : m_conns) {
        disconnect(c);
    }
    m_conns.clear();
    m_link = link;
    m_modeRequest = 0;
    m_storeRequest = 0;
    m_boardIdle = false;
    updateStoreButtons();
    m_modeKnown = false;
    for (ParamGroupBox* g : {m_cbf, m_estimator, m_gains, m_timing, m_advanced}) {
        g->setLink(link);
    }
    m_reference->setLink(link);
    // a recording has no board to send anything to (issue 23): Apply all is off, not only inert
    m_applyAllButton->setEnabled(link == nullptr || link->kind() != links::LinkKind::Replay);
    if (link != nullptr) {
        m_conns << connect(link, &links::Link::paramValueChanged, this, &ControlPanel::onParamValueChanged);
        m_conns << connect(link, &links::Link::commandFinished, this, &ControlPanel::onCommandFinished);
        const recording::ParamTable t = link->paramValues();
        for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
            if (t.known[i]) {
                onParamValueChanged(static_cast<std::uint16_t>(protocol::kParamTable[i].id), t.values[i], -1.0);
            }
        }
    }
    updateModeButtons();
}

void ControlPanel::setAngleUnit(AngleUnit u) {
    m_unit = u;
    for (ParamGroupBox* g : {m_cbf, m_estimator, m_gains, m_timing, m_advanced}) {
        g->setAngleUnit(u);
    }
    m_reference->setAngleUnit(u);
}

ParamField* ControlPanel::field(protocol::ParamId id) const {
    for (ParamGroupBox* g : {m_cbf, m_estimator, m_gains, m_timing, m_advanced}) {
        if (ParamField* f = g->field(id)) {
            return f;
        }
    }
    return nullptr;
}

float ControlPanel::valueInForce(protocol::ParamId id) const {
    if (const ParamField* f = field(id)) {
        if (f->inForce()) {
            return *f->inForce();
        }
    }
    if (!(m_link == nullptr)) {
        if (const std::optional<float> v = m_link->paramValues().value(id)) {
            return *v;
        }
    }
    const protocol::ParamInfo* info = protocol::findParam(id);
    return info != nullptr ? info->defaultValue : 0.0f;
}

QRadioButton* ControlPanel::modeButton(protocol::ControlMode m) const {
    const auto i = static_cast<std::size_t>(m);
    return i < m_modeButtons.size() ? m_modeButtons[i] : nullptr;
}

void ControlPanel::onParamValueChanged(std::uint16_t id, float value, double /*t_s*/) {
    const auto pid = static_cast<ParamId>(id);
    if (pid == ParamId::Mode) {
        noteMode(static_cast<protocol::ControlMode>(static_cast<int>(std::lround(value))));
    }
    if (ParamField* f = field(pid)) {
        f->setInForce(value);
    }
    emit paramInForce(pid, value);
}

void ControlPanel::noteMode(protocol::ControlMode mode) {
    if (m_modeKnown && mode == m_modeInForce) {
        return;
    }
    m_modeKnown = true;
    m_modeInForce = mode;
    updateModeButtons();
    updateInactiveFields();
}

void ControlPanel::updateInactiveFields() {
    using protocol::ControlMode;
    const QString mode = modeText(m_modeInForce);
    switch (m_modeInForce) {
    case ControlMode::LqrOnly:
        m_cbf->setInactive({ParamId::Gamma, ParamId::C1, ParamId::C2, ParamId::AlphaMax, ParamId::GammaD,
                            ParamId::CbfStartDelay},
                           tr("%1 has no safety filter; these take effect in a CBF mode.").arg(mode));
        m_gains->setInactive({ParamId::Kd1, ParamId::Kd2, ParamId::Kd3, ParamId::KdRef},
                             tr("the discrete gains Kd are used only in the discrete CBF mode."));
        break;
    case ControlMode::LqrContinuousCbf:
        m_cbf->setInactive({ParamId::GammaD}, tr("gamma_d belongs to the discrete CBF mode."));
        m_gains->setInactive({ParamId::Kd1, ParamId::Kd2, ParamId::Kd3, ParamId::KdRef},
                             tr("the discrete gains Kd are used only in the discrete CBF mode."));
        break;
    case ControlMode::LqrDiscreteCbf:
        m_cbf->setInactive({ParamId::Gamma, ParamId::C1, ParamId::C2},
                           tr("gamma, c1 and c2 belong to the continuous barrier h(x)."));
        m_gains->setInactive({ParamId::K1, ParamId::K2, ParamId::K3, ParamId::KRef},
                             tr("the continuous gains K are not used in the discrete CBF mode."));
        break;
    default:
        m_cbf->setInactive({}, {});
        m_gains->setInactive({}, {});
        break;
    }
}

void ControlPanel::updateModeButtons() {
    const bool haveLink = !(m_link == nullptr);
    for (QRadioButton* b : m_modeButtons) {
        b->setEnabled(haveLink && m_modeRequest == 0);
    }
    if (m_modeRequest != 0) {
        return;
    }
    if (m_modeProposed) {
        m_modeLabel->setText(QStringLiteral("<span style='background:#fff3c4'>&nbsp;%1&nbsp;</span> %2")
                                 .arg(tr("preset mode selected, not applied").toHtmlEscaped(),
                                      tr("in force: %1").arg(m_modeKnown ? modeText(m_modeInForce) : tr("unknown"))
                                          .toHtmlEscaped()));
        return;
    }
    if (m_modeKnown) {
        m_modeButtons[static_cast<std::size_t>(m_modeInForce)]->setChecked(true);
        m_modeLabel->setText(tr("in force: <b>%1</b>").arg(modeText(m_modeInForce).toHtmlEscaped()));
    } else {
        m_modeLabel->setText(tr("in force: unknown"));
    }
}

bool ControlPanel::requestMode(protocol::ControlMode mode) {
    if ((m_link == nullptr)) {
        return false;
    }
    m_modeProposed = false;
    m_modeButtons[static_cast<std::size_t>(mode)]->setChecked(true);
    m_modeRequest = m_link->setMode(mode);
    m_modeLabel->setText(QStringLiteral("<span style='background:#e1f0ff'>&nbsp;%1&nbsp;</span>")
                             .arg(tr("switching to %1...").arg(modeText(mode)).toHtmlEscaped()));
    for (QRadioButton* b : m_modeButtons) {
        b->setEnabled(false);
    }
    return true;
}

void ControlPanel::setBoardIdle(bool idle) {
    m_boardIdle = idle;
    updateStoreButtons();
}

void ControlPanel::updateStoreButtons() {
    const bool can = m_link != nullptr && m_boardIdle && m_storeRequest == 0;
    m_saveButton->setEnabled(can);
    m_restoreButton->setEnabled(can);
}

bool ControlPanel::saveToBoard() {
    if (m_link == nullptr || !m_boardIdle || m_storeRequest != 0) {
        return false;
    }
    m_storeRequest = m_link->saveParams();
    emit message(tr("saving the parameters in force on the board..."), false);
    updateStoreButtons();
    return true;
}

bool ControlPanel::restoreDefaults() {
    if (m_link == nullptr || !m_boardIdle || m_storeRequest != 0) {
        return false;
    }
    m_storeRequest = m_link->restoreDefaults();
    emit message(tr("restoring the default parameters on the board..."), false);
    updateStoreButtons();
    return true;
}

void ControlPanel::onCommandFinished(std::uint32_t id, const links::CommandOutcome& o) {
    if (id != 0 && id == m_storeRequest) {
        m_storeRequest = 0;
        updateStoreButtons();
        const bool save = o.command == links::Command::SaveParams;
        if (o.ok()) {
            emit message(save ? tr("saved to the board: it will start with these values")
                              : tr("defaults restored on the board (saved values erased); "
                                               "the fields show the values read back"),
                         false);
        } else {
            emit message(tr("%1 failed: %2")
                             .arg(save ? tr("save to board")
                                       : tr("restore defaults"),
                                  o.message),
                         true);
        }
        return;
    }
    // A mode switch is one MODE_SET, armed or not: the board applies a change of control
    // period (continuous 1 kHz <-> discrete Ts) at a tick boundary (docs/gui.md).
    if (id == 0 || id != m_modeRequest) {
        return;
    }
    m_modeRequest = 0;
    if (o.ok()) {
        m_modeKnown = true;
        m_modeInForce = o.mode;
        emit message(tr("mode: %1").arg(modeText(o.mode)), false);
        updateModeButtons();
    } else {
        updateModeButtons();
        m_modeLabel->setText(m_modeLabel->text() +
                             QStringLiteral("<br><span style='color:#b71c1c'>%1</span>").arg(tr("refused: %1").arg(o.message).toHtmlEscaped()));
        emit message(tr("mode refused: %1").arg(o.message), true);
    }
}

bool ControlPanel::loadPreset(const QString& name) {
    for (const Preset& p : m_presets) {
        if (p.name != name) {
            continue;
        }
        for (const auto& [id, value] : p.values) {
            if (ParamField* f = field(id)) {
                f->propose(value);
            }
        }
        m_reference->setProgram(p.reference);
        m_referenceProposed = true;
        m_modeProposed = p.mode != m_modeInForce || !m_modeKnown;
        m_modeButtons[static_cast<std::size_t>(p.mode)]->setChecked(true);
        m_gainsPrinted->setChecked(true);
        m_presetCombo->setCurrentIndex(m_presetCombo->findText(name));
        updateModeButtons();
        emit message(tr("preset %1 loaded: review, then Apply all").arg(name), false);
        return true;
    }
    return false;
}

void ControlPanel::applyAll() {
    if ((m_link == nullptr)) {
        emit message(tr("not connected"), true);
        return;
    }
    for (ParamGroupBox* g : {m_cbf, m_estimator, m_gains, m_timing, m_advanced}) {
        if (g->canApply()) {
            (void)g->apply();
        }
    }
    const int checked = m_modeGroup->checkedId();
    if (checked >= 0 && (m_modeProposed || !m_modeKnown || checked != static_cast<int>(m_modeInForce))) {
        (void)requestMode(static_cast<protocol::ControlMode>(checked));
    }
    if (m_referenceProposed) {
        m_referenceProposed = false;
        (void)m_reference->send();
    }
}

void ControlPanel::saveSettings(QSettings& s) const {
    s.beginGroup(QStringLiteral("params"));
    for (const protocol::ParamInfo& info : protocol::kParamTable) {
        if (const ParamField* f = field(info.id)) {
            if (f->inForce()) {
                s.setValue(QString::fromLatin1(info.name), static_cast<double>(*f->inForce()));
            }
        }
    }
    s.endGroup();
    s.beginGroup(QStringLiteral("design"));
    for (std::size_t i = 0; i < m_q.size(); ++i) {
        s.setValue(QStringLiteral("q%1").arg(i), m_q[i]->text());
        s.setValue(QStringLiteral("qd%1").arg(i), m_qd[i]->text());
    }
    s.setValue(QStringLiteral("designed"), m_gainsDesigned->isChecked());
    s.endGroup();
    if (m_modeKnown) {
        s.setValue(QStringLiteral("params/mode_in_force"), static_cast<int>(m_modeInForce));
    }
}

bool ControlPanel::restoreLastParameterSet(QSettings& s) {
    bool any = false;
    s.beginGroup(QStringLiteral("params"));
    for (const protocol::ParamInfo& info : protocol::kParamTable) {
        const QString key = QString::fromLatin1(info.name);
        if (!s.contains(key)) {
            continue;
        }
        if (ParamField* f = field(info.id)) {
            f->propose(static_cast<float>(s.value(key).toDouble()));
            any = true;
        }
    }
    s.endGroup();
    return any;
}

void ControlPanel::restoreDesignWeights(QSettings& s) {
    s.beginGroup(QStringLiteral("design"));
    for (std::size_t i = 0; i < m_q.size(); ++i) {
        if (s.contains(QStringLiteral("q%1").arg(i))) {
            m_q[i]->setText(s.value(QStringLiteral("q%1").arg(i)).toString());
            m_qd[i]->setText(s.value(QStringLiteral("qd%1").arg(i)).toString());
        }
    }
    if (s.value(QStringLiteral("designed"), false).toBool()) {
        m_gainsDesigned->setChecked(true);
    }
    s.endGroup();
}

} // namespace rwp::ui
