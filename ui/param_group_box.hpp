#pragma once
/// A titled group of ParamFields with Apply and Revert. Apply sends every edited field of the
/// group as one atomic write (links::Link::writeParams); each field turns "applied" only when
/// the firmware's readback matches, or shows the firmware's reason and keeps the value in force.

#include "device/links/link.hpp"
#include "ui/param_field.hpp"
#include "ui/units.hpp"

#include <QGroupBox>
#include <QHash>
#include <QPointer>
#include <QVector>

#include <cstdint>

class QFormLayout;
class QLabel;
class QPushButton;

namespace rwp::ui {

class ParamChoice;

class ParamGroupBox final : public QGroupBox {
    Q_OBJECT
public:
    ParamGroupBox(const QString& title, const QVector<protocol::ParamId>& ids,
                  QWidget* parent = nullptr);

    [[nodiscard]] const QVector<ParamField*>& fields() const { return m_fields; }
    [[nodiscard]] ParamField* field(protocol::ParamId id) const;
    [[nodiscard]] QPushButton* applyButton() const { return m_apply; }
    [[nodiscard]] QLabel* messageLabel() const { return m_message; }
    /// Extra rows (e.g. the gain designer) go into the form above the buttons.
    [[nodiscard]] QFormLayout* form() const { return m_form; }
    /// The drop-down of a choice parameter (estimator, robust_cbf), or nullptr.
    [[nodiscard]] ParamChoice* choice(protocol::ParamId id) const;

    void setLink(links::Link* link);
    void setAngleUnit(AngleUnit u);
    /// True when at least one field holds a valid edit and none is invalid.
    [[nodiscard]] bool canApply() const;
    [[nodiscard]] bool hasEdits() const;
    /// A write of this group is in flight.
    [[nodiscard]] bool isPending() const { return m_request != 0; }

public slots:
    /// Sends the edited fields. @return false if nothing was sent
    bool apply();
    void revert();

    /// Grey out the fields not used by the mode in force, with the reason on show (empty ids:
    /// every field active).
    void setInactive(const QVector<protocol::ParamId>& ids, const QString& reason);
    [[nodiscard]] QLabel* inactiveLabel() const { return m_inactiveNote; }

signals:
    /// A write of this group finished (ok or not).
    void applyFinished(bool ok, const QString& message);
    /// The "?" next to a field's name: open the guide at this section.
    void helpRequested(const QString& anchor);

private:
    void onWriteFinished(std::uint32_t requestId, const links::ParamWriteResult& result);
    void updateButtons();
    void showMessage(const QString& text, bool error);

    /// The widget in the field's form row: its drop-down for a choice, else the field.
    [[nodiscard]] QWidget* rowWidget(ParamField* f) const;

    QVector<ParamField*> m_fields;
    QHash<ParamField*, ParamChoice*> m_choices;
    QFormLayout* m_form = nullptr;
    QPushButton* m_apply = nullptr;
    QPushButton* m_revert = nullptr;
    QLabel* m_message = nullptr;
    QLabel* m_inactiveNote = nullptr;
    links::Link* m_link = nullptr; ///< not owned (the main window owns it)
    QMetaObject::Connection m_conn;
    std::uint32_t m_request = 0;
    QVector<ParamField*> m_sent;
};

} // namespace rwp::ui
