#pragma once
/// ExperimentDialog (Experiment > Run...): pick an experiment file (docs/experiments.md), see its
/// step list, run it on the link of the session with lab::ExperimentRunner (a progress bar,
/// the step in force highlighted, each finished step marked done or failed), STOP aborting it
/// (the runner disarms and closes the recording), and after the run write the lab report
/// (HTML + PDF, device/report) of its recordings. Not modal: the plots stay live behind it.

#include "device/lab/experiment.hpp"

#include <QDialog>
#include <QPointer>

#include <memory>

class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;

namespace rwp::ui {

class Session;

class ExperimentDialog final : public QDialog {
    Q_OBJECT
public:
    explicit ExperimentDialog(Session* session, QWidget* parent = nullptr);
    ~ExperimentDialog() override;

    /// Read an experiment file and list its steps. @return false with *error ("file:line: ...")
    bool loadFile(const QString& path, QString* error = nullptr);
    void setOutputDir(const QString& dir);
    [[nodiscard]] QString outputDir() const;
    void setStudentName(const QString& name);
    /// Start on the session's link. @return false with *error (nothing was sent then)
    bool run(QString* error = nullptr);
    /// The STOP button: abort the run (disarm, close the recording).
    void stop();
    [[nodiscard]] bool isRunning() const;
    /// Write report.html and report.pdf of the last run's recordings into the output folder.
    /// @return false with *message in words
    bool writeReport(QString* message = nullptr);

    [[nodiscard]] const lab::Experiment& experiment() const { return m_experiment; }
    [[nodiscard]] const lab::ExperimentResult& lastResult() const { return m_result; }
    [[nodiscard]] bool haveResult() const { return m_haveResult; }
    // widgets for tests
    [[nodiscard]] QListWidget* stepList() const { return m_steps; }
    [[nodiscard]] QProgressBar* progressBar() const { return m_progress; }
    [[nodiscard]] QPushButton* stopButton() const { return m_stop; }
    [[nodiscard]] QPushButton* runButton() const { return m_run; }
    [[nodiscard]] QPushButton* reportButton() const { return m_report; }
    [[nodiscard]] QLabel* statusLabel() const { return m_status; }
    /// Row of the step in force (-1 when idle).
    [[nodiscard]] int highlightedStep() const { return m_highlight; }

signals:
    /// The run ended (completed, aborted or refused); the board is disarmed.
    void runFinished(const rwp::lab::ExperimentResult& result);
    /// Something for the main window's log.
    void message(const QString& text, bool error);

protected:
    /// Esc while a run is in progress is STOP (the dialog stays open to show the result).
    void reject() override;

private:
    void chooseFile();
    void chooseFolder();
    void highlight(int index);
    void markStep(int index, bool ok, const QString& text);
    void onFinished(const lab::ExperimentResult& r);
    void updateButtons();
    void dropRunner();

    Session* m_session = nullptr;
    lab::Experiment m_experiment;
    bool m_loaded = false;
    lab::ExperimentResult m_result;
    bool m_haveResult = false;
    std::unique_ptr<lab::ExperimentRunner> m_runner;
    int m_highlight = -1;
    QString m_automaticFolder; ///< the folder proposed for the loaded experiment
    QLabel* m_title = nullptr;
    QLabel* m_description = nullptr;
    QLineEdit* m_folder = nullptr;
    QLineEdit* m_student = nullptr;
    QListWidget* m_steps = nullptr;
    QProgressBar* m_progress = nullptr;
    QLabel* m_status = nullptr;
    QPushButton* m_open = nullptr;
    QPushButton* m_run = nullptr;
    QPushButton* m_stop = nullptr;
    QPushButton* m_report = nullptr;
};

/// The folder of the shipped lab experiments (the data folder's labs/: <exe>/../share/rwp-bench/labs,
/// staged from resources/labs in the build tree) if it can be found, else "".
[[nodiscard]] QString labsFolder();

} // namespace rwp::ui
