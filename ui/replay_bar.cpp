#include "ui/replay_bar.hpp"

#include "device/links/link.hpp"
#include "device/links/playback.hpp"

#include <QAction>
#include <QComboBox>
#include <QLabel>
#include <QSlider>
#include <QStyle>

#include <algorithm>
#include <cmath>

namespace rwp::ui {

namespace {
constexpr int kSliderStepsPerSecond = 1000; // slider unit: 1 ms
constexpr int kPollMs = 100;
} // namespace

QString formatPlayTime(double seconds) {
    if (!std::isfinite(seconds)) {
        return QStringLiteral("-");
    }
    const bool negative = seconds < 0.0;
    const double a = std::fabs(seconds);
    const int minutes = static_cast<int>(a / 60.0);
    const double rest = a - 60.0 * minutes;
    return QStringLiteral("%1%2:%3")
        .arg(negative ? QStringLiteral("-") : QString())
        .arg(minutes)
        .arg(rest, 4, 'f', 1, QLatin1Char('0'));
}

ReplayBar::ReplayBar(QWidget* parent) : QToolBar(parent) {
    setObjectName(QStringLiteral("replayBar"));
    setWindowTitle(tr("Replay"));
    setMovable(false);
    setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    auto* title = new QLabel(tr("Replay:"), this);
    title->setContentsMargins(6, 0, 4, 0);
    addWidget(title);
    m_play = addAction(style()->standardIcon(QStyle::SP_MediaPause), tr("Pause"));
    m_play->setObjectName(QStringLiteral("replayPlay"));
    m_play->setToolTip(tr("Play or pause the recording (the plots keep what was shown)"));
    connect(m_play, &QAction::triggered, this, [this] { setPlaying(!isPlaying()); });

    m_speed = new QComboBox(this);
    m_speed->setObjectName(QStringLiteral("replaySpeed"));
    m_speed->setToolTip(tr("Playback speed: recorded seconds per second"));
    for (double f : kSpeeds) {
        m_speed->addItem(tr("%1x").arg(f), f);
    }
    m_speed->setCurrentIndex(2);
    connect(m_speed, qOverload<int>(&QComboBox::activated), this,
            [this](int i) { setSpeed(m_speed->itemData(i).toDouble()); });
    addWidget(m_speed);

    m_slider = new QSlider(Qt::Horizontal, this);
    m_slider->setObjectName(QStringLiteral("replaySeek"));
    m_slider->setToolTip(tr("Where the replay is in the file; drag or click to jump there"));
    m_slider->setMinimumWidth(240);
    m_slider->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    m_slider->setPageStep(5 * kSliderStepsPerSecond);
    m_slider->setSingleStep(kSliderStepsPerSecond / 10);
    connect(m_slider, &QSlider::sliderPressed, this, [this] { m_dragging = true; });
    connect(m_slider, &QSlider::sliderReleased, this, [this] {
        m_dragging = false;
        seekTo(m_t0 + static_cast<double>(m_slider->value()) / kSliderStepsPerSecond);
    });
    // clicks on the groove and keyboard steps (not the drag itself, handled on release)
    connect(m_slider, &QSlider::actionTriggered, this, [this](int action) {
        if (action != QAbstractSlider::SliderMove) {
            const int v = m_slider->sliderPosition();
            seekTo(m_t0 + static_cast<double>(v) / kSliderStepsPerSecond);
        }
    });
    addWidget(m_slider);

    m_time = new QLabel(this);
    m_time->setObjectName(QStringLiteral("replayTime"));
    m_time->setContentsMargins(6, 0, 6, 0);
    m_time->setToolTip(tr("Time of the newest replayed sample / duration of the file"));
    addWidget(m_time);

    m_poll.setInterval(kPollMs);
    connect(&m_poll, &QTimer::timeout, this, &ReplayBar::poll);
    setVisible(false);
}

void ReplayBar::setLink(links::Link* link) {
    if (m_link != nullptr) {
        m_link->disconnect(this);
    }
    m_link = nullptr;
    links::PlaybackControl* p = link != nullptr ? link->playback() : nullptr;
    if (p == nullptr || !p->canSeek()) {
        m_poll.stop();
        setVisible(false);
        return;
    }
    m_link = link;
    connect(link, &QObject::destroyed, this, [this] {
        m_link = nullptr;
        m_poll.stop();
        setVisible(false);
    });
    m_t0 = p->seekStart();
    m_t1 = std::max(p->seekEnd(), m_t0);
    m_slider->setRange(0, static_cast<int>(std::lround((m_t1 - m_t0) * kSliderStepsPerSecond)));
    m_slider->setValue(0);
    const double f = p->speed();
    int best = 0;
    for (int i = 0; i < m_speed->count(); ++i) {
        if (std::fabs(m_speed->itemData(i).toDouble() - f) <
            std::fabs(m_speed->itemData(best).toDouble() - f)) {
            best = i;
        }
    }
    m_speed->setCurrentIndex(best);
    updatePlayText();
    poll();
    m_poll.start();
    setVisible(true);
}

links::PlaybackControl* ReplayBar::control() const {
    return m_link != nullptr ? m_link->playback() : nullptr;
}

void ReplayBar::seekTo(double t_s) {
    if (control() == nullptr) {
        return;
    }
    const double t = std::clamp(t_s, m_t0, m_t1);
    emit aboutToSeek(t);
    // after the end the replay has stopped: open it again (from the start), then seek
    if (m_link->state() == links::LinkState::Disconnected) {
        m_link->open();
    }
    if (links::PlaybackControl* p = control()) {
        p->seek(t);
    }
    m_seekedTo = t;
    m_seekPending = true;
    m_timeAtSeek = m_link->lastSampleTime();
    m_slider->setValue(static_cast<int>(std::lround((t - m_t0) * kSliderStepsPerSecond)));
    m_time->setText(tr("%1 / %2").arg(formatPlayTime(t - m_t0), formatPlayTime(m_t1 - m_t0)));
}

void ReplayBar::setPlaying(bool play) {
    if (control() == nullptr) {
        return;
    }
    if (play && m_link->state() == links::LinkState::Disconnected) {
        // at the end: play again from the start
        emit aboutToSeek(m_t0);
        m_link->open();
    }
    if (links::PlaybackControl* p = control()) {
        if (play) {
            p->resume();
        } else {
            p->pause();
        }
    }
    updatePlayText();
}

bool ReplayBar::isPlaying() const {
    const links::PlaybackControl* p = control();
    return p != nullptr && !p->isPaused() && m_link->state() != links::LinkState::Disconnected;
}

void ReplayBar::setSpeed(double factor) {
    links::PlaybackControl* p = control();
    if (p == nullptr || !(factor > 0.0)) {
        return;
    }
    p->setSpeed(factor);
    for (int i = 0; i < m_speed->count(); ++i) {
        if (std::fabs(m_speed->itemData(i).toDouble() - factor) < 1e-9) {
            m_speed->setCurrentIndex(i);
        }
    }
}

double ReplayBar::speed() const {
    const links::PlaybackControl* p = control();
    return p != nullptr ? p->speed() : 1.0;
}

void ReplayBar::updatePlayText() {
    const bool playing = isPlaying();
    m_play->setText(playing ? tr("Pause") : tr("Play"));
    m_play->setIcon(style()->standardIcon(playing ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
}

void ReplayBar::poll() {
    if (m_link == nullptr) {
        return;
    }
    updatePlayText();
    double t = m_link->lastSampleTime();
    if (m_seekPending && t == m_timeAtSeek) {
        t = m_seekedTo; // nothing delivered since the seek (paused): show where it will go on
    } else {
        m_seekPending = false;
    }
    const double shown = t < m_t0 ? m_t0 : std::min(t, m_t1);
    if (!m_dragging && !m_slider->isSliderDown()) {
        m_slider->setValue(static_cast<int>(std::lround((shown - m_t0) * kSliderStepsPerSecond)));
    }
    m_time->setText(tr("%1 / %2").arg(formatPlayTime(shown - m_t0), formatPlayTime(m_t1 - m_t0)));
}

} // namespace rwp::ui
