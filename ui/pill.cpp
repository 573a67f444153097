#include "ui/pill.hpp"

#include "ui/palette.hpp"

#include <QLabel>

namespace rwp::ui {

QColor pillColor(PillKind kind) {
    switch (kind) {
    case PillKind::Good:
        return palette::good();
    case PillKind::Busy:
        return palette::busy();
    case PillKind::Bad:
        return palette::bad();
    case PillKind::Idle:
        break;
    }
    return palette::idle();
}

QString pillSymbol(PillKind kind) {
    switch (kind) {
    case PillKind::Good:
        return QStringLiteral("\u25CF"); // filled circle
    case PillKind::Busy:
        return QStringLiteral("\u25D0"); // half circle
    case PillKind::Bad:
        return QStringLiteral("\u2716"); // heavy cross
    case PillKind::Idle:
        break;
    }
    return QStringLiteral("\u25CB"); // empty circle
}

void setPill(QLabel* l, const QString& text, PillKind kind) {
    l->setText(QStringLiteral("%1 %2").arg(pillSymbol(kind), text));
    l->setProperty("pillKind", static_cast<int>(kind));
    l->setProperty("pillText", text);
    l->setStyleSheet(QStringLiteral("QLabel { background:%1; color:white; border-radius:9px; padding:2px 10px; "
                                    "font-weight:bold; }")
                         .arg(pillColor(kind).name()));
}

} // namespace rwp::ui
