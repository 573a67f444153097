#pragma once
/// Board > Update firmware...: writes a Teensy 3.2 image (the packaged one by default) with
/// links::FirmwareFlasher and shows each step: the image checked as soon as it is chosen (a bad
/// one is refused before anything is written, with its reason), the loader found or how to get
/// it, when to press the button on the Teensy, the programming progress, and the identity of the
/// board that comes back against the image's.

#include <QDialog>
#include <QString>

class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;

namespace rwp::links {
class FirmwareFlasher;
}

namespace rwp::ui {

class FirmwareDialog final : public QDialog {
    Q_OBJECT
public:
    /// @param port the board's serial port ("" = the Teensy found by its USB ids)
    explicit FirmwareDialog(const QString& port, QWidget* parent = nullptr);

    [[nodiscard]] QString imagePath() const;
    void setImagePath(const QString& path);
    /// The loader to use ("" = teensy_loader_cli on PATH); tests point it at a stand-in.
    void setLoader(const QString& loader);
    /// Starts the update (what the Update button does).
    void startUpdate();
    [[nodiscard]] bool succeeded() const { return m_succeeded; }
    [[nodiscard]] QString port() const { return m_port; }
    [[nodiscard]] QLabel* instructionLabel() const { return m_instruction; }
    [[nodiscard]] QLabel* imageLabel() const { return m_imageInfo; }
    [[nodiscard]] QProgressBar* progressBar() const { return m_progress; }
    [[nodiscard]] QPushButton* updateButton() const { return m_update; }

signals:
    /// The update ended (ok: the board runs the image).
    void updateFinished(bool ok, const QString& message);

protected:
    void reject() override;

private:
    void checkImage();
    void refreshLoader();

    QString m_port;
    QString m_loader;
    bool m_imageOk = false;
    bool m_loaderOk = false;
    bool m_succeeded = false;
    QLineEdit* m_image = nullptr;
    QLabel* m_imageInfo = nullptr;
    QLabel* m_loaderInfo = nullptr;
    QLabel* m_portInfo = nullptr;
    QLabel* m_instruction = nullptr;
    QProgressBar* m_progress = nullptr;
    QPushButton* m_update = nullptr;
    QPushButton* m_close = nullptr;
    links::FirmwareFlasher* m_flasher = nullptr;
};

} // namespace rwp::ui
