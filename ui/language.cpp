#include "ui/language.hpp"

#include <QCoreApplication>
#include <QFile>
#include <QLibraryInfo>
#include <QTranslator>

#include <memory>

namespace rwp::ui {

namespace {
QString g_current = QStringLiteral("en");
std::unique_ptr<QTranslator> g_app;   // ours (embedded)
std::unique_ptr<QTranslator> g_qtBase; // Qt's own dialogs and buttons (Debian qt6-translations-l10n)

void removeTranslators() {
    for (auto* t : {&g_app, &g_qtBase}) {
        if (*t) {
            QCoreApplication::removeTranslator(t->get());
            t->reset();
        }
    }
}
} // namespace

QStringList availableLanguages() { return {QStringLiteral("en"), QStringLiteral("pt_BR")}; }

QString languageName(const QString& lang) {
    if (lang == QLatin1String("pt_BR")) {
        return QStringLiteral("Português (Brasil)");
    }
    return QStringLiteral("English");
}

QString normalizeLanguage(const QString& name) {
    const QString n = name.trimmed().toLower().replace(QLatin1Char('-'), QLatin1Char('_'));
    if (n == QLatin1String("pt") || n.startsWith(QLatin1String("pt_"))) {
        return QStringLiteral("pt_BR");
    }
    if (n == QLatin1String("en") || n.startsWith(QLatin1String("en_")) || n == QLatin1String("c") ||
        n == QLatin1String("posix")) {
        return QStringLiteral("en");
    }
    return {};
}

QString chooseLanguage(const QString& asked, const QString& saved, const QLocale& system) {
    for (const QString& s : {asked, saved}) {
        const QString n = normalizeLanguage(s);
        if (!n.isEmpty()) {
            return n;
        }
    }
    return system.language() == QLocale::Portuguese ? QStringLiteral("pt_BR") : QStringLiteral("en");
}

bool installLanguage(const QString& lang) {
    const QString n = normalizeLanguage(lang);
    if (n.isEmpty()) {
        return false;
    }
    removeTranslators();
    if (n == QLatin1String("en")) {
        g_current = n;
        return true;
    }
    auto app = std::make_unique<QTranslator>();
    if (!app->load(QStringLiteral(":/rwpbench/i18n/rwpbench_%1.qm").arg(n))) {
        g_current = QStringLiteral("en");
        return false;
    }
    QCoreApplication::installTranslator(app.get());
    g_app = std::move(app);
    auto qt = std::make_unique<QTranslator>();
    if (qt->load(QStringLiteral("qtbase_%1").arg(n), QLibraryInfo::path(QLibraryInfo::TranslationsPath))) {
        QCoreApplication::installTranslator(qt.get());
        g_qtBase = std::move(qt);
    }
    g_current = n;
    return true;
}

QString currentLanguage() { return g_current; }

QString guideUrlFor(const QString& lang) {
    if (lang != QLatin1String("en")) {
        const QString path = QStringLiteral(":/rwpbench/help/guide_%1.html").arg(lang);
        if (QFile::exists(path)) {
            return QStringLiteral("qrc") + path;
        }
    }
    return QStringLiteral("qrc:/rwpbench/help/guide.html");
}

} // namespace rwp::ui
