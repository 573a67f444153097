#include "ui/firmware_dialog.hpp"

#include "device/links/firmware_flasher.hpp"
#include "device/links/firmware_image.hpp"
#include "ui/palette.hpp"

#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

namespace rwp::ui {

using Stage = links::FirmwareFlasher::Stage;

FirmwareDialog::FirmwareDialog(const QString& port, QWidget* parent) : QDialog(parent), m_port(port) {
    setObjectName(QStringLiteral("firmwareDialog"));
    setWindowTitle(tr("Update the board's firmware"));
    auto* layout = new QVBoxLayout(this);
    auto* intro = new QLabel(tr("Writes a new firmware image to the Teensy 3.2 over USB, then reconnects and checks that "
                                "the board runs it. The board is disarmed and the motor stays off while it is written."),
                             this);
    intro->setWordWrap(true);
    layout->addWidget(intro);

    auto* form = new QFormLayout;
    auto* imageRow = new QHBoxLayout;
    m_image = new QLineEdit(this);
    m_image->setObjectName(QStringLiteral("firmwareImage"));
    auto* browse = new QPushButton(tr("Browse..."), this);
    imageRow->addWidget(m_image, 1);
    imageRow->addWidget(browse);
    form->addRow(tr("Image"), imageRow);
    m_imageInfo = new QLabel(this);
    m_imageInfo->setObjectName(QStringLiteral("firmwareImageInfo"));
    m_imageInfo->setWordWrap(true);
    form->addRow(QString(), m_imageInfo);
    m_portInfo = new QLabel(m_port.isEmpty() ? tr("the Teensy's USB serial port (found by its USB ids)") : m_port, this);
    form->addRow(tr("Board"), m_portInfo);
    m_loaderInfo = new QLabel(this);
    m_loaderInfo->setWordWrap(true);
    m_loaderInfo->setTextInteractionFlags(Qt::TextSelectableByMouse);
    form->addRow(tr("Loader"), m_loaderInfo);
    layout->addLayout(form);

    m_instruction = new QLabel(tr("Choose the image, then Update."), this);
    m_instruction->setObjectName(QStringLiteral("firmwareInstruction"));
    m_instruction->setWordWrap(true);
    m_instruction->setMinimumHeight(48);
    QFont f = m_instruction->font();
    f.setPointSizeF(f.pointSizeF() * 1.15);
    f.setBold(true);
    m_instruction->setFont(f);
    layout->addWidget(m_instruction);
    m_progress = new QProgressBar(this);
    m_progress->setRange(0, 100);
    m_progress->setValue(0);
    layout->addWidget(m_progress);

    auto* buttons = new QDialogButtonBox(this);
    m_update = buttons->addButton(tr("Update"), QDialogButtonBox::AcceptRole);
    m_update->setObjectName(QStringLiteral("firmwareUpdate"));
    m_close = buttons->addButton(QDialogButtonBox::Close);
    layout->addWidget(buttons);

    m_flasher = new links::FirmwareFlasher(this);
    connect(m_flasher, &links::FirmwareFlasher::stageChanged, this, [this](Stage s, const QString& text) {
        QString words = text;
        if (s == Stage::WaitingForButton) {
            words = tr("Waiting for the Teensy's bootloader. If nothing happens within a few seconds, press the "
                       "button on the Teensy once.");
        } else if (s == Stage::Programming) {
            words = tr("Writing the image: do not unplug the board.");
        } else if (s == Stage::Reconnecting) {
            words = tr("Written. Waiting for the board to come back...");
        }
        m_instruction->setText(words);
        m_instruction->setStyleSheet(s == Stage::Failed ? QStringLiteral("color: %1").arg(palette::bad().name())
                                     : s == Stage::Done ? QStringLiteral("color: %1").arg(palette::good().name())
                                                        : QString());
    });
    connect(m_flasher, &links::FirmwareFlasher::progress, m_progress, &QProgressBar::setValue);
    connect(m_flasher, &links::FirmwareFlasher::finished, this, [this](bool ok, const QString& message) {
        m_succeeded = ok;
        m_update->setEnabled(!ok);
        m_image->setEnabled(true);
        m_close->setText(tr("Close"));
        if (ok) {
            m_instruction->setText(tr("Done: the board runs %1.").arg(m_flasher->image().identity.summary()));
        }
        emit updateFinished(ok, message);
    });
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Firmware image"), QFileInfo(imagePath()).absolutePath(),
                                                       tr("Intel HEX (*.hex)"));
        if (!p.isEmpty()) {
            setImagePath(p);
        }
    });
    connect(m_image, &QLineEdit::editingFinished, this, &FirmwareDialog::checkImage);
    connect(m_update, &QPushButton::clicked, this, &FirmwareDialog::startUpdate);
    connect(m_close, &QPushButton::clicked, this, &FirmwareDialog::reject);

    refreshLoader();
    setImagePath(links::packagedTeensyImage());
    resize(620, 340);
}

QString FirmwareDialog::imagePath() const { return m_image->text().trimmed(); }

void FirmwareDialog::setImagePath(const QString& path) {
    m_image->setText(path);
    checkImage();
}

void FirmwareDialog::setLoader(const QString& loader) {
    m_loader = loader;
    refreshLoader();
}

void FirmwareDialog::refreshLoader() {
    QString why;
    const QString found = links::findTeensyLoader(m_loader, &why);
    m_loaderOk = !found.isEmpty();
    m_loaderInfo->setText(m_loaderOk ? found : why);
    m_loaderInfo->setStyleSheet(m_loaderOk ? QString() : QStringLiteral("color: %1").arg(palette::bad().name()));
    m_update->setEnabled(m_imageOk && m_loaderOk);
}

void FirmwareDialog::checkImage() {
    const QString p = imagePath();
    if (p.isEmpty()) {
        m_imageOk = false;
        m_imageInfo->setText(tr("No image: the packaged one is not installed; choose a .hex file."));
    } else {
        const links::FirmwareImage img = links::readTeensy32Image(p);
        m_imageOk = img.ok;
        m_imageInfo->setText(img.ok ? tr("RWP Bench firmware %1, %2 bytes").arg(img.identity.summary()).arg(img.bytes)
                                    : tr("Refused: %1").arg(img.error));
    }
    m_imageInfo->setStyleSheet(m_imageOk ? QString() : QStringLiteral("color: %1").arg(palette::bad().name()));
    m_update->setEnabled(m_imageOk && m_loaderOk && !m_flasher->running());
}

void FirmwareDialog::startUpdate() {
    if (m_flasher->running()) {
        return;
    }
    checkImage();
    if (!m_imageOk || !m_loaderOk) {
        return;
    }
    m_succeeded = false;
    m_update->setEnabled(false);
    m_image->setEnabled(false);
    m_close->setText(tr("Cancel"));
    m_progress->setValue(0);
    links::FlashOptions o;
    o.image = imagePath();
    o.port = m_port;
    o.loader = m_loader;
    m_flasher->start(o);
}

void FirmwareDialog::reject() {
    if (m_flasher->running()) {
        m_flasher->cancel(); // Cancel while writing: the board waits in its bootloader
        return;
    }
    QDialog::reject();
}

} // namespace rwp::ui
