// MainWindow: recording, export, saving plots, folders and settings (the file side of the
// window; the writing itself is the Session's, through recording::Recorder).
#include "ui/main_window.hpp"

#include "ui/connection_bar.hpp"
#include "ui/control_panel.hpp"
#include "ui/phase_portrait.hpp"
#include "ui/safety_bar.hpp"
#include "ui/signal_plots.hpp"

#include <QApplication>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMessageBox>
#include <QSettings>
#include <QTabWidget>
#include <qcustomplot.h>

namespace rwp::ui {

bool MainWindow::startRecording(const QString& path) {
    QString error;
    if (!m_session->startRecording(path, &error)) {
        m_connBar->showRecording(false);
        return false;
    }
    return true;
}

bool MainWindow::stopRecording() { return m_session->stopRecording(); }

void MainWindow::onRecordingStopped(const QString& path, bool ok) {
    m_connBar->showRecording(false);
    m_connBar->showRecordInfo(tr(" last: %1 ").arg(QFileInfo(path).fileName()), path, false);
    if (ok) {
        log(m_session->lastRunSummary().text(angleFactor(m_unit), angleName(m_unit)));
    }
    emit recordingFinished(path);
    if (ok && m_summaryDialogs && isVisible() && dialogsAllowed()) {
        showRunSummary();
    }
}

void MainWindow::showRunSummary() {
    auto* box = new QMessageBox(QMessageBox::Information, tr("Run summary"),
                                QFileInfo(m_session->lastRecordingPath()).fileName(), QMessageBox::Ok, this);
    box->setObjectName(QStringLiteral("runSummary"));
    box->setInformativeText(m_session->lastRunSummary().text(angleFactor(m_unit), angleName(m_unit)));
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setModal(false);
    box->show();
}

void MainWindow::updateRecordInfo() {
    if (!isRecording()) {
        return;
    }
    const recording::Recorder& r = m_session->recorder();
    const QString name = QFileInfo(r.path()).fileName();
    m_connBar->showRecordInfo(QStringLiteral(" \u25CF %1  %2  %3 s ")
                                  .arg(name, humanBytes(r.bytesWritten()))
                                  .arg(m_session->summary().duration(), 0, 'f', 0),
                              tr("%1\n%2 samples written, %3 dropped")
                                  .arg(r.currentFilePath())
                                  .arg(r.samplesWritten())
                                  .arg(r.samplesDropped()),
                              true);
}

bool MainWindow::exportCsv(const QString& path, bool visibleOnly, QString* error) {
    const PlotHistory& h = m_session->history();
    const double t0 = visibleOnly ? m_plots->viewStart() : h.firstTime();
    const double t1 = visibleOnly ? m_plots->viewEnd() : h.lastTime();
    return m_session->exportCsv(path, t0, t1,
                                visibleOnly ? QStringLiteral("visible window") : QStringLiteral("whole session"),
                                error);
}

void MainWindow::openRecordingDialog() {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open recording"), recordingFolder(),
                                                   tr("Recordings (*.csv)"));
    if (!f.isEmpty()) {
        (void)openReplay(f);
    }
}

void MainWindow::exportDialog(bool visibleOnly) {
    const QString suggested = QDir(m_exportFolder).filePath(
        QStringLiteral("rwp-export-%1.csv").arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"))));
    QString path = QFileDialog::getSaveFileName(
        this, visibleOnly ? tr("Export visible window") : tr("Export whole session"), suggested, tr("CSV (*.csv)"));
    if (path.isEmpty()) {
        return;
    }
    if (!path.endsWith(QStringLiteral(".csv"))) {
        path += QStringLiteral(".csv");
    }
    m_exportFolder = QFileInfo(path).absolutePath();
    QString error;
    QApplication::setOverrideCursor(Qt::WaitCursor);
    const bool ok = exportCsv(path, visibleOnly, &error);
    QApplication::restoreOverrideCursor();
    if (!ok) {
        QMessageBox::warning(this, tr("Export failed"), error);
    }
}

bool MainWindow::savePlots(const QString& path, QString* error) {
    if (m_tabs->currentWidget() == m_phase) {
        const QString ext = QFileInfo(path).suffix().toLower();
        QCustomPlot* p = m_phase->plot();
        const bool ok = ext == QLatin1String("pdf")   ? p->savePdf(path)
                        : ext == QLatin1String("png") ? p->savePng(path, 0, 0, 2.0)
                                                      : false;
        if (!ok && error != nullptr) {
            *error = tr("could not write %1 (phase portrait: .png or .pdf)").arg(path);
        }
        return ok;
    }
    return m_plots->save(path, error);
}

void MainWindow::savePlotsDialog() {
    QString filters = tr("PNG image (*.png);;PDF document (*.pdf)");
#ifdef RWP_HAVE_QT_SVG
    filters += tr(";;SVG drawing (*.svg)");
#endif
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Save plot"),
        QDir(m_exportFolder)
            .filePath(QStringLiteral("rwp-plot-%1.png")
                          .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss")))),
        filters);
    if (path.isEmpty()) {
        return;
    }
    m_exportFolder = QFileInfo(path).absolutePath();
    QString error;
    if (!savePlots(path, &error)) {
        QMessageBox::warning(this, tr("Save failed"), error);
    } else {
        log(tr("saved plot %1").arg(path));
    }
}

void MainWindow::chooseRecordingFolder() {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Recording folder"), recordingFolder());
    if (!dir.isEmpty()) {
        setRecordingFolder(dir);
        log(tr("recordings go to %1").arg(dir));
    }
}

// ------------------------------------------------------------------------------------------
// Settings
// ------------------------------------------------------------------------------------------

void MainWindow::loadSettings() {
    QSettings s;
    if (s.contains(QStringLiteral("window/geometry"))) {
        restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    }
    if (s.contains(QStringLiteral("window/state"))) {
        restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    }
    setRecordingFolder(s.value(QStringLiteral("folders/recordings"), recordingFolder()).toString());
    m_exportFolder = s.value(QStringLiteral("folders/export"), m_exportFolder).toString();
    setAngleUnit(s.value(QStringLiteral("view/degrees"), false).toBool() ? AngleUnit::Degree : AngleUnit::Radian);
    m_safetyBar->setWindowLength(s.value(QStringLiteral("view/window_s"), 10.0).toDouble());
    m_tabs->setCurrentIndex(s.value(QStringLiteral("view/tab"), 0).toInt());
    m_control->restoreDesignWeights(s);
    refreshPorts();
    const QString last = s.value(QStringLiteral("link/last_port")).toString();
    if (!last.isEmpty()) {
        m_connBar->setPortText(last);
    }
}

void MainWindow::saveSettings() {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
    s.setValue(QStringLiteral("folders/recordings"), recordingFolder());
    s.setValue(QStringLiteral("folders/export"), m_exportFolder);
    s.setValue(QStringLiteral("view/degrees"), m_unit == AngleUnit::Degree);
    s.setValue(QStringLiteral("view/window_s"), m_safetyBar->windowLength());
    s.setValue(QStringLiteral("view/tab"), m_tabs->currentIndex());
    const links::Link* link = m_session->link();
    if (link != nullptr && link->kind() == links::LinkKind::Serial) {
        s.setValue(QStringLiteral("link/last_port"), link->description());
    } else if (!m_connBar->portText().isEmpty()) {
        s.setValue(QStringLiteral("link/last_port"), m_connBar->portText());
    }
    if (link != nullptr && link->kind() != links::LinkKind::Replay) {
        m_control->saveSettings(s);
    }
}

} // namespace rwp::ui
