#include "scripted_run.hpp"

#include "ui/control_panel.hpp"
#include "ui/help_browser.hpp"
#include "ui/param_field.hpp"
#include "ui/main_window.hpp"
#include "ui/session.hpp"
#include "ui/units.hpp"

#include <QApplication>
#include <QFileInfo>
#include <QTimer>

#include <algorithm>
#include <cstdio>

namespace rwp::app {

ScriptedRun::ScriptedRun(ui::MainWindow& window, const ui::AppOptions& options)
    : QObject(&window), m_window(window), m_options(options) {
    m_unattended = m_options.quitAfter >= 0.0 || !m_options.screenshot.isEmpty();
    ui::Session* session = window.session();
    if (!m_options.record.isEmpty() || m_unattended) {
        window.setSummaryDialogs(false);
    }
    connect(session, &ui::Session::recordingStarted, this, [](const QString& path) {
        std::printf("recording: %s\n", qPrintable(path));
        std::fflush(stdout);
    });
    connect(session, &ui::Session::recordingStopped, this,
            [session, &window](const QString& path, bool ok, const QString& error) {
                if (!ok) {
                    std::fprintf(stderr, "rwpbench: recording %s failed: %s\n", qPrintable(path), qPrintable(error));
                    // the rows before the error are the recording: its summary follows
                }
                const ui::AngleUnit u = window.angleUnit();
                // the recorder's numbers describe the file on disk (rows, times, what it lacks)
                const recording::RecordingSummary file = session->recorder().summary();
                std::printf("recorded: %s (%llu samples)\nfile: %s\nrun summary:\n%s\n", qPrintable(path),
                            static_cast<unsigned long long>(file.samples), file.toText().c_str(),
                            qPrintable(session->lastRunSummary().text(ui::angleFactor(u), ui::angleName(u))));
                std::fflush(stdout);
            });
    const bool linkAsked = m_options.demo || !m_options.port.isEmpty() || !m_options.replay.isEmpty();
    connect(session, &ui::Session::linkStateChanged, this, [this, linkAsked](links::LinkState s, const QString& why) {
        if (m_connected && s != links::LinkState::Connected && !m_linkLost &&
            m_window.isRecording()) {
            // the board died (or the cable): say so now; the recording marks the cut
            // ('# link_lost') and the exit code will say it (7)
            m_linkLost = true;
            const links::Link* link = m_window.link();
            m_lostWhy = QStringLiteral("the link to %1 was lost at t = %2 s: %3")
                            .arg(link != nullptr ? link->description() : QString())
                            .arg(link != nullptr ? link->lastSampleTime() : -1.0, 0, 'f', 3)
                            .arg(why);
            std::fprintf(stderr, "rwpbench: %s; the recording marks the cut (# link_lost)\n",
                         qPrintable(m_lostWhy));
            std::fflush(stderr);
        }
        if (s == links::LinkState::Connected) {
            if (!m_connected) {
                m_connected = true;
                onConnected();
            }
        } else if (linkAsked && !m_connected &&
                   (s == links::LinkState::Lost || s == links::LinkState::VersionMismatch)) {
            onStartupFailure(why);
        }
    });
    if (session->link() != nullptr && session->link()->state() == links::LinkState::Connected) {
        m_connected = true;
        QTimer::singleShot(0, this, &ScriptedRun::onConnected);
    }
    if (m_unattended) {
        // an unattended run that never connects must not hang
        const double limit = std::max(m_options.quitAfter, m_options.screenshotAfter) + 20.0;
        QTimer::singleShot(static_cast<int>(limit * 1000.0), this, [this] {
            if (!m_connected) {
                const links::Link* link = m_window.link();
                std::fprintf(stderr, "rwpbench: never connected: %s\n",
                             link == nullptr ? "no link" : qPrintable(link->stateReason()));
                QApplication::exit(6);
            }
        });
    }
}

void ScriptedRun::onStartupFailure(const QString& what) {
    if (m_reported) {
        return;
    }
    m_reported = true;
    const links::Link* link = m_window.link();
    const QString text = QStringLiteral("%1: %2").arg(link != nullptr ? link->description() : QString(), what);
    std::fprintf(stderr, "rwpbench: %s\n", qPrintable(text));
    if (!m_unattended) {
        m_window.reportProblem(tr("Cannot connect"), tr("Cannot connect to %1").arg(text));
    }
}

void ScriptedRun::onConnected() {
    if (!m_options.params.empty()) {
        // --set: the fields edited and applied the way a user does it (readback shown in them)
        ui::ControlPanel* panel = m_window.controlPanel();
        for (const auto& [id, value] : m_options.params) {
            if (ui::ParamField* f = panel->field(id)) {
                f->propose(value);
            }
        }
        m_options.params.clear();
        panel->applyAll();
    }
    if (!m_options.record.isEmpty()) {
        // the file's '# param_initial' lines are the board's readback: wait for it (at most 3 s;
        // what is still unknown then is left out and params_read_back says how many are in)
        const links::Link* link = m_window.link();
        if (link != nullptr && !link->paramValues().complete() && m_readbackWaitMs < 3000) {
            m_readbackWaitMs += 20;
            QTimer::singleShot(20, this, &ScriptedRun::onConnected);
            return;
        }
        const QString path = m_options.record;
        m_options.record.clear();
        QString error;
        if (!m_window.session()->startRecording(path, &error)) {
            std::fprintf(stderr, "rwpbench: --record %s: %s\n", qPrintable(path), qPrintable(error));
            QApplication::exit(3);
            return;
        }
    }
    if (m_options.quitAfter >= 0.0) {
        const double s = m_options.quitAfter;
        m_options.quitAfter = -1.0;
        QTimer::singleShot(static_cast<int>(s * 1000.0), this, [this] {
            const bool ok = !m_window.isRecording() || m_window.stopRecording();
            std::fflush(stdout);
            if (ok && m_linkLost) {
                std::fprintf(stderr, "rwpbench: the run was cut short: %s (exit 7)\n", qPrintable(m_lostWhy));
                std::fflush(stderr);
                QApplication::exit(7);
                return;
            }
            QApplication::exit(ok ? 0 : 4);
        });
    }
    if (!m_options.screenshot.isEmpty()) {
        const QString path = m_options.screenshot;
        m_options.screenshot.clear();
        QTimer::singleShot(static_cast<int>(m_options.screenshotAfter * 1000.0), this, [this, path] {
            m_window.refreshNow();
            QWidget* shown = &m_window;
            if (m_window.helpBrowser() != nullptr && m_window.helpBrowser()->isVisible()) {
                shown = m_window.helpBrowser();
            }
            const bool ok = shown->grab().save(path);
            std::printf("screenshot: %s %s\n", qPrintable(path), ok ? "saved" : "FAILED");
            std::fflush(stdout);
            QApplication::exit(ok ? 0 : 5);
        });
    }
}

} // namespace rwp::app
