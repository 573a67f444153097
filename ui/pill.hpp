#pragma once
/// A "pill": a QLabel showing a state as a symbol + word on a coloured background (the word
/// and the symbol carry the meaning; the colour repeats it).

#include <QColor>
#include <QString>

class QLabel;

namespace rwp::ui {

/// What a pill says. The symbol differs per kind so that the state reads without colour.
enum class PillKind { Idle, Busy, Good, Bad };

/// Sets the text (symbol + text), the colour, and the properties "pillText" (text alone) and
/// "pillKind" (int of PillKind).
void setPill(QLabel* label, const QString& text, PillKind kind);
[[nodiscard]] QColor pillColor(PillKind kind);
/// "○", "◐", "●", "✖".
[[nodiscard]] QString pillSymbol(PillKind kind);

} // namespace rwp::ui
