#include "ui/help_browser.hpp"

#include "core/platform/platform.hpp"
#include "ui/language.hpp"

#include <QDebug>
#include <QDialogButtonBox>
#include <QPushButton>
#include <QTextBrowser>
#include <QUrl>
#include <QVBoxLayout>

namespace rwp::ui {

QString HelpBrowser::guideUrl() { return guideUrlFor(currentLanguage()); }

HelpBrowser::HelpBrowser(QWidget* parent) : QDialog(parent) {
    setObjectName(QStringLiteral("helpBrowser"));
    setWindowTitle(tr("RWP Bench guide"));
    auto* layout = new QVBoxLayout(this);
    m_browser = new QTextBrowser(this);
    m_browser->setObjectName(QStringLiteral("helpText"));
    m_browser->setOpenExternalLinks(false);
    showGuideAt({});
    layout->addWidget(m_browser);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    auto* back = buttons->addButton(tr("Back"), QDialogButtonBox::ActionRole);
    connect(back, &QPushButton::clicked, m_browser, &QTextBrowser::backward);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::hide);
    layout->addWidget(buttons);
    resize(720, 640);
}

void HelpBrowser::showGuideAt(const QString& anchor) {
    const QString guide = guideUrl();
    if (guide.isEmpty()) {
        // an incomplete installation: say where the guide should be instead of an empty page
        const QString where = QString::fromStdString(platform::searchedFor("help/guide.html"));
        qWarning("rwpbench: the guide is not installed: looked for %s", qPrintable(where));
        m_browser->setPlainText(tr("The guide is not installed: looked for %1.").arg(where));
        return;
    }
    QUrl url(guide);
    if (!anchor.isEmpty()) {
        url.setFragment(anchor);
    }
    m_browser->setSource(url);
    if (!anchor.isEmpty()) {
        m_browser->scrollToAnchor(anchor);
    }
}

void HelpBrowser::showSection(const QString& anchor) {
    showGuideAt(anchor);
    show();
    raise();
    activateWindow();
}

} // namespace rwp::ui
