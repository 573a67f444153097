#pragma once
/// The window's language: English (the source strings) or Brazilian Portuguese
/// (resources/translations/rwpbench_pt_BR.ts, compiled by lrelease into the data folder's
/// translations/rwpbench_pt_BR.qm: core/platform findData). Chosen
/// once at start-up, before any window exists: --lang, else the choice saved from
/// Help > Language, else the system locale (pt_* -> pt_BR), else English.

#include <QLocale>
#include <QString>
#include <QStringList>

namespace rwp::ui {

/// The languages the window speaks: "en", "pt_BR".
[[nodiscard]] QStringList availableLanguages();
/// "English", "Português (Brasil)": each language named in itself.
[[nodiscard]] QString languageName(const QString& lang);
/// "pt_BR" for "pt_BR", "pt-BR", "pt", "pt_PT"...; "en" for "en", "en_US", "C"...; "" if unknown.
[[nodiscard]] QString normalizeLanguage(const QString& name);
/// The language to use: asked (--lang) if set, else saved (the Help > Language choice), else
/// the system locale's, else "en".
[[nodiscard]] QString chooseLanguage(const QString& asked, const QString& saved, const QLocale& system);
/// Installs the translators of lang on the application (replacing earlier ones): ours and Qt's
/// own (standard buttons). Numbers keep '.' in every language (fields and files). @return false
/// if lang is unknown, its compiled translation is missing from the data folder, or no application
/// object exists yet (the translators are its children).
bool installLanguage(const QString& lang);
/// The language installed last ("en" before any).
[[nodiscard]] QString currentLanguage();
/// The in-app guide of lang as a file:// URL (the data folder's help/guide[_pt_BR].html; English
/// if lang has none), "" if the data folder has no guide.
[[nodiscard]] QString guideUrlFor(const QString& lang);

} // namespace rwp::ui
