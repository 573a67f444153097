#pragma once
/// A one-line label that never pushes its neighbours off the window (issue 23, 1280x720): when
/// the space it gets is narrower than its text it draws the text elided (in the middle by
/// default, so a file name keeps its start and its end) and its tooltip shows the whole text
/// (above the tooltip set with setToolTip, if any). text() stays the whole text.

#include <QLabel>

namespace rwp::ui {

class ElidedLabel final : public QLabel {
    Q_OBJECT
public:
    explicit ElidedLabel(const QString& text = {}, QWidget* parent = nullptr);

    void setElideMode(Qt::TextElideMode mode);
    /// The width it asks for at most [px] (its size hint; it takes more if there is room and the
    /// text needs it). 0: the whole text's width.
    void setPreferredWidth(int px);
    /// It gives way only below this width [px] (its minimum size hint, capped at the whole
    /// text's width): a label that matters more than its neighbours keeps a short text whole.
    /// Default: six characters.
    void setMinimumKeep(int px);
    /// The text as drawn now (elided or whole).
    [[nodiscard]] QString shownText() const;
    [[nodiscard]] bool isElided() const { return shownText() != text(); }
    /// What the tooltip shows: the whole text when it is elided, then the tooltip set.
    [[nodiscard]] QString fullToolTip() const;

    [[nodiscard]] QSize sizeHint() const override;
    [[nodiscard]] QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;
    bool event(QEvent* e) override;

private:
    [[nodiscard]] int textWidth() const;
    Qt::TextElideMode m_mode = Qt::ElideMiddle;
    int m_preferred = 0;
    int m_keep = -1; ///< setMinimumKeep [px], -1: six characters
};

} // namespace rwp::ui
