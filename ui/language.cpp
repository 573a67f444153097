#include "ui/language.hpp"

#include "core/platform/platform.hpp"

#include <QCoreApplication>
#include <QFile>
#include <QLibraryInfo>
#include <QPointer>
#include <QTranslator>
#include <QUrl>

namespace rwp::ui {

namespace {
QString g_current = QStringLiteral("en");
// Owned by the application object (deleted with it, never after it).
QPointer<QTranslator> g_app;    // ours (the data folder's translations/)
QPointer<QTranslator> g_qtBase; // Qt's own dialogs and buttons (Debian qt6-translations-l10n)

void removeTranslators() {
    for (QPointer<QTranslator>* t : {&g_app, &g_qtBase}) {
        if (*t) {
            QCoreApplication::removeTranslator(t->data());
            delete t->data();
        }
        *t = nullptr;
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
    QCoreApplication* app = QCoreApplication::instance();
    if (n.isEmpty() || app == nullptr) {
        return false;
    }
    removeTranslators();
    g_current = QStringLiteral("en");
    if (n == QLatin1String("en")) {
        return true;
    }
    auto* ours = new QTranslator(app);
    const std::string qm = platform::findData("translations/rwpbench_" + n.toStdString() + ".qm");
    if (qm.empty() || !ours->load(QString::fromStdString(qm))) {
        delete ours;
        return false;
    }
    QCoreApplication::installTranslator(ours);
    g_app = ours;
    auto* qt = new QTranslator(app);
    if (qt->load(QStringLiteral("qtbase_%1").arg(n), QLibraryInfo::path(QLibraryInfo::TranslationsPath))) {
        QCoreApplication::installTranslator(qt);
        g_qtBase = qt;
    } else {
        delete qt;
    }
    g_current = n;
    return true;
}

QString currentLanguage() { return g_current; }

QString guideUrlFor(const QString& lang) {
    std::string path;
    if (lang != QLatin1String("en")) {
        path = platform::findData("help/guide_" + lang.toStdString() + ".html");
    }
    if (path.empty()) {
        path = platform::findData("help/guide.html");
    }
    return path.empty() ? QString() : QUrl::fromLocalFile(QString::fromStdString(path)).toString();
}

} // namespace rwp::ui
