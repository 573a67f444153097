#include "ui/elided_label.hpp"

#include <QEvent>
#include <QHelpEvent>
#include <QPainter>
#include <QStyle>
#include <QStyleOption>
#include <QToolTip>

#include <algorithm>

namespace rwp::ui {

ElidedLabel::ElidedLabel(const QString& text, QWidget* parent) : QLabel(text, parent) {
    setTextFormat(Qt::PlainText);
    setWordWrap(false);
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
}

void ElidedLabel::setElideMode(Qt::TextElideMode mode) {
    m_mode = mode;
    update();
}

void ElidedLabel::setPreferredWidth(int px) {
    m_preferred = std::max(0, px);
    updateGeometry();
}

int ElidedLabel::textWidth() const {
    const QMargins m = contentsMargins();
    return fontMetrics().horizontalAdvance(text()) + m.left() + m.right() + 2 * margin() + 4;
}

void ElidedLabel::setMinimumKeep(int px) {
    m_keep = px;
    updateGeometry();
}

QSize ElidedLabel::sizeHint() const {
    const QSize h = QLabel::sizeHint();
    const int w = m_preferred > 0 ? std::min(textWidth(), m_preferred) : textWidth();
    return {w, h.height()};
}

QSize ElidedLabel::minimumSizeHint() const {
    const QSize h = QLabel::minimumSizeHint();
    const int keep = m_keep >= 0 ? m_keep : fontMetrics().horizontalAdvance(QStringLiteral("M")) * 6;
    return {std::min(textWidth(), keep), h.height()};
}

QString ElidedLabel::shownText() const {
    const int avail = contentsRect().width() - 2 * margin();
    return fontMetrics().elidedText(text(), m_mode, std::max(0, avail));
}

QString ElidedLabel::fullToolTip() const {
    const QString tip = toolTip();
    if (!isElided() || tip.contains(text().trimmed())) {
        return tip;
    }
    return tip.isEmpty() ? text().trimmed() : text().trimmed() + QStringLiteral("\n\n") + tip;
}

void ElidedLabel::paintEvent(QPaintEvent* /*event*/) {
    QPainter p(this);
    QStyleOption opt;
    opt.initFrom(this);
    style()->drawPrimitive(QStyle::PE_Widget, &opt, &p, this);
    const QRect r = contentsRect().adjusted(margin(), margin(), -margin(), -margin());
    style()->drawItemText(&p, r, static_cast<int>(alignment()) | Qt::TextSingleLine, palette(), isEnabled(),
                          shownText(), foregroundRole());
}

bool ElidedLabel::event(QEvent* e) {
    if (e->type() == QEvent::ToolTip) {
        const QString tip = fullToolTip();
        auto* he = static_cast<QHelpEvent*>(e);
        if (tip.isEmpty()) {
            QToolTip::hideText();
            e->ignore();
        } else {
            QToolTip::showText(he->globalPos(), tip, this);
        }
        return true;
    }
    return QLabel::event(e);
}

} // namespace rwp::ui
