#pragma once
/// The in-app guide (F1, Help > Guide): resources/help/guide.html, installed in the data folder's
/// help/ (core/platform findData; staged in the build tree),
/// shown in a QTextBrowser that can open at a section (the "?" next to a field).

#include <QDialog>

class QTextBrowser;

namespace rwp::ui {

class HelpBrowser final : public QDialog {
    Q_OBJECT
public:
    explicit HelpBrowser(QWidget* parent = nullptr);
    /// Show the guide at the section anchor ("" = top).
    void showSection(const QString& anchor);
    [[nodiscard]] QTextBrowser* browser() const { return m_browser; }
    /// The guide of the current language as a file:// URL ("" when it is not installed).
    static QString guideUrl();

private:
    void showGuideAt(const QString& anchor);
    QTextBrowser* m_browser = nullptr;
};

} // namespace rwp::ui
