#include "ui/experiment_dialog.hpp"

#include "core/platform/platform.hpp"
#include "device/lab/experiment_report.hpp"
#include "ui/palette.hpp"
#include "ui/session.hpp"

#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace rwp::ui {

namespace {
constexpr int kProgressSteps = 1000;
const QString kPending = QStringLiteral("     ");
const QString kRunning = QStringLiteral("▶  ");
const QString kDone = QStringLiteral("✓  ");
const QString kFailed = QStringLiteral("✗  ");
constexpr int kBaseText = Qt::UserRole + 1; // the step's text without its mark

/// Marks a step: mark + its own text.
void setMark(QListWidgetItem* it, const QString& mark) { it->setText(mark + it->data(kBaseText).toString()); }
} // namespace

QString labsFolder() {
    const std::string dir = platform::findData("labs");
    return dir.empty() ? QString() : QDir(QString::fromStdString(dir)).absolutePath();
}

ExperimentDialog::ExperimentDialog(Session* session, QWidget* parent) : QDialog(parent), m_session(session) {
    setObjectName(QStringLiteral("experimentDialog"));
    setWindowTitle(tr("Run an experiment"));
    setModal(false);
    resize(620, 640);
    auto* layout = new QVBoxLayout(this);

    auto* top = new QHBoxLayout;
    m_title = new QLabel(tr("No experiment chosen."), this);
    m_title->setObjectName(QStringLiteral("experimentTitle"));
    QFont tf = m_title->font();
    tf.setBold(true);
    m_title->setFont(tf);
    m_title->setWordWrap(true);
    top->addWidget(m_title, 1);
    m_open = new QPushButton(tr("Open experiment..."), this);
    m_open->setObjectName(QStringLiteral("experimentOpen"));
    connect(m_open, &QPushButton::clicked, this, &ExperimentDialog::chooseFile);
    top->addWidget(m_open);
    layout->addLayout(top);
    m_description = new QLabel(this);
    m_description->setWordWrap(true);
    layout->addWidget(m_description);

    auto* form = new QFormLayout;
    auto* folderRow = new QHBoxLayout;
    m_folder = new QLineEdit(this);
    m_folder->setObjectName(QStringLiteral("experimentFolder"));
    m_folder->setPlaceholderText(tr("folder for the recordings and the report"));
    folderRow->addWidget(m_folder, 1);
    auto* browse = new QPushButton(tr("Browse..."), this);
    connect(browse, &QPushButton::clicked, this, &ExperimentDialog::chooseFolder);
    folderRow->addWidget(browse);
    form->addRow(tr("Save to:"), folderRow);
    m_student = new QLineEdit(this);
    m_student->setObjectName(QStringLiteral("experimentStudent"));
    m_student->setPlaceholderText(tr("student or group name, printed on the report"));
    form->addRow(tr("Student / group:"), m_student);
    layout->addLayout(form);

    layout->addWidget(new QLabel(tr("Steps (the one in force is highlighted):"), this));
    m_steps = new QListWidget(this);
    m_steps->setObjectName(QStringLiteral("experimentSteps"));
    m_steps->setSelectionMode(QAbstractItemView::NoSelection);
    m_steps->setFocusPolicy(Qt::NoFocus);
    m_steps->setWordWrap(true); // a long set step (the paper gains) stays readable
    layout->addWidget(m_steps, 1);
    m_progress = new QProgressBar(this);
    m_progress->setObjectName(QStringLiteral("experimentProgress"));
    m_progress->setRange(0, kProgressSteps);
    m_progress->setValue(0);
    m_progress->setFormat(tr("%p %"));
    layout->addWidget(m_progress);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("experimentStatus"));
    m_status->setWordWrap(true);
    layout->addWidget(m_status);

    auto* buttons = new QHBoxLayout;
    m_run = new QPushButton(tr("Run"), this);
    m_run->setObjectName(QStringLiteral("experimentRun"));
    connect(m_run, &QPushButton::clicked, this, [this] {
        QString why;
        if (!run(&why)) {
            m_status->setText(tr("Not started: %1").arg(why));
        }
    });
    m_stop = new QPushButton(tr("STOP (disarm, end the run)"), this);
    m_stop->setObjectName(QStringLiteral("experimentStop"));
    m_stop->setStyleSheet(QStringLiteral("QPushButton { background: %1; color: white; font-weight: bold; padding: 4px 10px; }"
                                         "QPushButton:disabled { background: #b9b9b9; }")
                              .arg(palette::bad().name()));
    connect(m_stop, &QPushButton::clicked, this, &ExperimentDialog::stop);
    m_report = new QPushButton(tr("Write lab report"), this);
    m_report->setObjectName(QStringLiteral("experimentReport"));
    connect(m_report, &QPushButton::clicked, this, [this] {
        QString msg;
        (void)writeReport(&msg);
        m_status->setText(msg);
    });
    auto* close = new QPushButton(tr("Close"), this);
    connect(close, &QPushButton::clicked, this, &QDialog::close);
    buttons->addWidget(m_run);
    buttons->addWidget(m_stop);
    buttons->addStretch(1);
    buttons->addWidget(m_report);
    buttons->addWidget(close);
    layout->addLayout(buttons);

    if (m_session != nullptr) {
        // a new link ends a run on the old one (the old link is deleted later, after this)
        connect(m_session, &Session::linkChanged, this, [this] {
            if (isRunning()) {
                m_runner->stop(tr("the link was changed"));
            }
            dropRunner();
            updateButtons();
        });
        connect(m_session, &Session::linkStateChanged, this, [this] { updateButtons(); });
    }
    const QString labs = labsFolder();
    m_status->setText(labs.isEmpty() ? tr("Open an experiment file, choose a folder, then Run.")
                                     : tr("Open an experiment file (the shipped labs are in %1), choose a folder, then Run.")
                                           .arg(QDir::toNativeSeparators(labs)));
    updateButtons();
}

ExperimentDialog::~ExperimentDialog() = default;

void ExperimentDialog::dropRunner() {
    if (m_runner && !m_runner->isRunning()) {
        m_runner.reset();
    }
}

bool ExperimentDialog::loadFile(const QString& path, QString* error) {
    if (isRunning()) {
        if (error != nullptr) {
            *error = tr("an experiment is running");
        }
        return false;
    }
    lab::Experiment e;
    lab::ExperimentError err;
    if (!lab::loadExperimentFile(path, e, err)) {
        const QString why = err.toString();
        m_status->setText(tr("Cannot use this experiment: %1").arg(why));
        if (error != nullptr) {
            *error = why;
        }
        return false;
    }
    m_experiment = e;
    m_loaded = true;
    m_haveResult = false;
    m_highlight = -1;
    const QString title = e.localTitle(); // the lab file's title_<lang> in the window's language
    m_title->setText(title.isEmpty() ? e.name : tr("%1: %2").arg(e.name, title));
    m_description->setText(tr("%1\n%2 steps, at least %3 s of run time.")
                               .arg(e.localDescription())
                               .arg(e.steps.size())
                               .arg(e.plannedSeconds(), 0, 'f', 1)
                               .trimmed());
    m_steps->clear();
    for (int i = 0; i < e.steps.size(); ++i) {
        const lab::ExperimentStep& s = e.steps[i];
        const QString text = s.text(); // names the step's label already
        auto* item = new QListWidgetItem;
        item->setData(kBaseText, tr("%1. %2").arg(i + 1).arg(text));
        setMark(item, kPending);
        item->setToolTip(tr("%1\n%2, line %3").arg(text, s.where).arg(s.line));
        m_steps->addItem(item);
    }
    m_progress->setValue(0);
    // a folder per experiment, unless the user chose one
    const QString automatic = QDir(QDir::homePath()).filePath(QStringLiteral("rwp-labs/%1").arg(e.name));
    if (m_folder->text().isEmpty() || m_folder->text() == m_automaticFolder) {
        m_folder->setText(automatic);
    }
    m_automaticFolder = automatic;
    m_status->setText(tr("Ready: %1 steps. Run starts them on the board; STOP ends the run at once.").arg(e.steps.size()));
    updateButtons();
    return true;
}

void ExperimentDialog::setOutputDir(const QString& dir) { m_folder->setText(dir); }
QString ExperimentDialog::outputDir() const { return m_folder->text().trimmed(); }
void ExperimentDialog::setStudentName(const QString& name) { m_student->setText(name); }
bool ExperimentDialog::isRunning() const { return m_runner && m_runner->isRunning(); }

bool ExperimentDialog::run(QString* error) {
    auto refuse = [&](const QString& why) {
        if (error != nullptr) {
            *error = why;
        }
        emit message(tr("experiment not started: %1").arg(why), true);
        return false;
    };
    if (!m_loaded) {
        return refuse(tr("no experiment chosen"));
    }
    if (isRunning()) {
        return refuse(tr("it is running already"));
    }
    links::Link* link = m_session != nullptr ? m_session->link() : nullptr;
    if (link == nullptr || link->state() != links::LinkState::Connected) {
        return refuse(tr("connect to a board or start the demo first"));
    }
    if (link->kind() == links::LinkKind::Replay) {
        return refuse(tr("a replayed recording cannot run an experiment"));
    }
    m_runner = std::make_unique<lab::ExperimentRunner>(*link);
    connect(m_runner.get(), &lab::ExperimentRunner::stepStarted, this, [this](int i, const QString&) { highlight(i); });
    connect(m_runner.get(), &lab::ExperimentRunner::stepFinished, this,
            [this](int i, bool ok, const QString& text) { markStep(i, ok, text); });
    connect(m_runner.get(), &lab::ExperimentRunner::progress, this, [this](double f, double t) {
        m_progress->setValue(static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * kProgressSteps)));
        if (m_highlight >= 0 && m_highlight < m_steps->count()) {
            m_status->setText(tr("Step %1 of %2: %3  (run time %4 s)")
                                  .arg(m_highlight + 1)
                                  .arg(m_steps->count())
                                  .arg(m_experiment.steps[m_highlight].text())
                                  .arg(t, 0, 'f', 1));
        }
    });
    connect(m_runner.get(), &lab::ExperimentRunner::recordingStarted, this,
            [this](const QString& path) { emit message(tr("experiment: recording %1").arg(path), false); });
    connect(m_runner.get(), &lab::ExperimentRunner::aborting, this,
            [this](const QString& why) { m_status->setText(tr("Stopping: %1. Disarming the board...").arg(why)); });
    connect(m_runner.get(), &lab::ExperimentRunner::finished, this, &ExperimentDialog::onFinished);
    lab::ExperimentRunnerOptions opt;
    opt.outputDir = outputDir();
    opt.appVersion = Session::appVersion();
    for (int i = 0; i < m_steps->count(); ++i) {
        QListWidgetItem* it = m_steps->item(i);
        setMark(it, kPending);
        it->setBackground(QBrush());
        QFont f = it->font();
        f.setBold(false);
        it->setFont(f);
    }
    m_highlight = -1;
    m_progress->setValue(0);
    QString why;
    if (!m_runner->start(m_experiment, opt, &why)) {
        m_runner.reset();
        updateButtons();
        return refuse(why);
    }
    m_haveResult = false;
    m_status->setText(tr("Running..."));
    emit message(tr("experiment %1 started, recordings into %2").arg(m_experiment.name, opt.outputDir), false);
    updateButtons();
    return true;
}

void ExperimentDialog::stop() {
    if (isRunning()) {
        m_runner->stop();
    }
}

void ExperimentDialog::reject() {
    if (isRunning()) {
        stop();
        return;
    }
    QDialog::reject();
}

void ExperimentDialog::highlight(int index) {
    if (m_highlight >= 0 && m_highlight < m_steps->count()) {
        QListWidgetItem* old = m_steps->item(m_highlight);
        old->setBackground(QBrush());
        QFont f = old->font();
        f.setBold(false);
        old->setFont(f);
    }
    m_highlight = index;
    if (index < 0 || index >= m_steps->count()) {
        return;
    }
    QListWidgetItem* it = m_steps->item(index);
    QColor bg = palette::skyBlue();
    bg.setAlpha(90);
    it->setBackground(bg);
    QFont f = it->font();
    f.setBold(true);
    it->setFont(f);
    setMark(it, kRunning);
    m_steps->scrollToItem(it);
}

void ExperimentDialog::markStep(int index, bool ok, const QString& text) {
    if (index < 0 || index >= m_steps->count()) {
        return;
    }
    QListWidgetItem* it = m_steps->item(index);
    setMark(it, ok ? kDone : kFailed);
    if (!ok) {
        QColor bg = palette::vermillion();
        bg.setAlpha(70);
        it->setBackground(bg);
        it->setToolTip(text);
    }
}

void ExperimentDialog::onFinished(const lab::ExperimentResult& r) {
    m_result = r;
    m_haveResult = true;
    highlight(-1);
    if (r.aborted && r.failedStep >= 0 && r.failedStep < m_steps->count()) {
        markStep(r.failedStep, false, r.message); // the step in force when the run ended
    }
    if (r.ok) {
        m_progress->setValue(kProgressSteps);
    }
    int complete = 0;
    for (const lab::ExperimentRecording& rec : r.recordings) {
        complete += rec.complete ? 1 : 0;
    }
    const QString board = r.disarmConfirmed ? tr("the board is disarmed")
                                            : tr("the disarm was not confirmed: the board stops by its own link timeout");
    if (r.ok) {
        m_status->setText(tr("Completed: %1 recordings in %2; %3. Write lab report makes report.html and report.pdf.")
                              .arg(complete)
                              .arg(outputDir(), board));
    } else {
        m_status->setText(tr("Aborted: %1. %2 complete recordings, the last one closed with its rows so far; %3.")
                              .arg(r.message)
                              .arg(complete)
                              .arg(board));
    }
    emit message(tr("experiment %1: %2").arg(m_experiment.name, r.ok ? tr("completed") : r.message), !r.ok);
    updateButtons();
    emit runFinished(r);
}

bool ExperimentDialog::writeReport(QString* message) {
    auto fail = [&](const QString& why) {
        if (message != nullptr) {
            *message = why;
        }
        emit this->message(why, true);
        return false;
    };
    if (!m_haveResult) {
        return fail(tr("No run to report on yet."));
    }
    // the same report as rwpctl writes after an experiment (device/lab/experiment_report)
    lab::ExperimentReportRequest req;
    req.outputDir = outputDir();
    req.experiment = m_experiment;
    req.result = m_result;
    req.studentName = m_student->text().trimmed();
    req.appVersion = Session::appVersion();
    if (const links::Link* link = m_session != nullptr ? m_session->link() : nullptr) {
        req.identity = link->identity();
        req.linkDescription = link->description();
    }
    QStringList written;
    QString why;
    if (!lab::writeExperimentReport(req, &written, &why)) {
        return fail(tr("Report not written: %1").arg(why));
    }
    if (message != nullptr) {
        *message = tr("Report written: %1").arg(written.join(tr(" and ")));
    }
    emit this->message(tr("report written: %1").arg(written.join(QStringLiteral(", "))), false);
    return true;
}

void ExperimentDialog::chooseFile() {
    QString start = labsFolder();
    if (!m_experiment.sourcePath.isEmpty()) {
        start = QFileInfo(m_experiment.sourcePath).absolutePath();
    }
    const QString path = QFileDialog::getOpenFileName(this, tr("Open an experiment"), start,
                                                      tr("Experiments (*.json);;All files (*)"));
    if (!path.isEmpty()) {
        (void)loadFile(path);
    }
}

void ExperimentDialog::chooseFolder() {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Folder for the recordings and the report"), outputDir());
    if (!dir.isEmpty()) {
        m_folder->setText(dir);
    }
}

void ExperimentDialog::updateButtons() {
    const bool running = isRunning();
    const links::Link* link = m_session != nullptr ? m_session->link() : nullptr;
    const bool canRun = m_loaded && !running && link != nullptr && link->kind() != links::LinkKind::Replay &&
                        link->state() == links::LinkState::Connected;
    m_run->setEnabled(canRun);
    m_run->setToolTip(canRun ? tr("Start the steps on the board") : tr("Choose an experiment and connect a board (or the demo)"));
    m_stop->setEnabled(running);
    m_open->setEnabled(!running);
    m_folder->setEnabled(!running);
    m_report->setEnabled(!running && m_haveResult && !m_result.recordings.isEmpty());
}

} // namespace rwp::ui
