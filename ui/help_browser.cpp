#include "ui/help_browser.hpp"

#include "ui/language.hpp"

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
    m_browser->setSource(QUrl(guideUrl()));
    layout->addWidget(m_browser);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    auto* back = buttons->addButton(tr("Back"), QDialogButtonBox::ActionRole);
    connect(back, &QPushButton::clicked, m_browser, &QTextBrowser::backward);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::hide);
    layout->addWidget(buttons);
    resize(720, 640);
}

void HelpBrowser::showSection(const QString& anchor) {
    QUrl url(guideUrl());
    if (!anchor.isEmpty()) {
        url.setFragment(anchor);
    }
    m_browser->setSource(url);
    if (!anchor.isEmpty()) {
        m_browser->scrollToAnchor(anchor);
    }
    show();
    raise();
    activateWindow();
}

} // namespace rwp::ui
