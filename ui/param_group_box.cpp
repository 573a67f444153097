#include "ui/param_group_box.hpp"

#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>

#include "ui/param_choice.hpp"
#include "ui/param_words.hpp"
#include <QPushButton>

namespace rwp::ui {

ParamGroupBox::ParamGroupBox(const QString& title, const QVector<protocol::ParamId>& ids,
                             QWidget* parent)
    : QGroupBox(title, parent) {
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(8, 8, 8, 6);
    outer->setSpacing(4);
    m_form = new QFormLayout;
    m_form->setLabelAlignment(Qt::AlignLeft | Qt::AlignVCenter);
    // the numbers are short: the fields keep a narrow width and the plain-words labels get the
    // room (one line at 1280x720 in English, at most two in Portuguese)
    m_form->setFieldGrowthPolicy(QFormLayout::FieldsStayAtSizeHint);
    m_form->setRowWrapPolicy(QFormLayout::WrapLongRows); // a long plain-words label puts its field below
    m_form->setHorizontalSpacing(8);
    m_form->setVerticalSpacing(3);
    m_inactiveNote = new QLabel(this);
    m_inactiveNote->setObjectName(QStringLiteral("inactiveNote"));
    m_inactiveNote->setWordWrap(true);
    m_inactiveNote->setStyleSheet(QStringLiteral("QLabel { color:#5a646e; font-style:italic; }"));
    m_inactiveNote->hide();
    outer->addWidget(m_inactiveNote);
    outer->addLayout(m_form);
    for (protocol::ParamId id : ids) {
        const protocol::ParamInfo* info = protocol::findParam(id);
        if (info == nullptr) {
            continue;
        }
        auto* f = new ParamField(*info, this);
        m_fields.push_back(f);
        auto* label = new QLabel(this);
        label->setObjectName(QStringLiteral("label_%1").arg(QString::fromLatin1(info->name)));
        // one line; a label too long for the dock puts its field on the next row (WrapLongRows)
        label->setWordWrap(false);
        connect(label, &QLabel::linkActivated, this, [this](const QString& link) {
            emit helpRequested(link.startsWith(QStringLiteral("help:")) ? link.mid(5) : link);
        });
        const QVector<ParamChoiceWords> choices = paramChoices(id);
        if (choices.isEmpty()) {
            m_form->addRow(label, f);
        } else {
            // a named choice: the drop-down is the row's widget, the field keeps the state
            auto* choice = new ParamChoice(f, choices, this);
            m_choices.insert(f, choice);
            f->hide();
            m_form->addRow(label, choice);
        }
        // the reason of an invalid or refused value, next to the field (issue 23: not only on
        // hover); the row exists only while there is something to say
        auto* reason = new QLabel(this);
        reason->setObjectName(QStringLiteral("reason_%1").arg(QString::fromLatin1(info->name)));
        reason->setWordWrap(true);
        reason->setStyleSheet(QStringLiteral("color:#b71c1c;"));
        m_form->addRow(QString(), reason);
        const int reasonRow = m_form->rowCount() - 1;
        m_form->setRowVisible(reasonRow, false);
        auto showReason = [this, f, reason, reasonRow] {
            const ParamField::State st = f->state();
            QString why;
            if (st == ParamField::State::Invalid) {
                why = tr("invalid: %1").arg(f->invalidReason());
            } else if ((st == ParamField::State::Refused || st == ParamField::State::Edited) && !f->refusal().isEmpty()) {
                why = tr("refused: %1").arg(f->refusal());
            }
            reason->setText(why);
            m_form->setRowVisible(reasonRow, !why.isEmpty());
        };
        connect(f, &ParamField::fieldStateChanged, this, showReason);
        connect(f, &QLineEdit::textEdited, this, showReason); // (another reason, same state; after the field's own slot)
        connect(f, &ParamField::fieldStateChanged, this, &ParamGroupBox::updateButtons);
        connect(f, &QLineEdit::textChanged, this, &ParamGroupBox::updateButtons);
        connect(f, &QLineEdit::returnPressed, this, [this] {
            if (canApply()) {
                (void)apply();
            }
        });
    }
    auto* buttons = new QHBoxLayout;
    m_message = new QLabel(this);
    m_message->setObjectName(QStringLiteral("message"));
    m_message->setWordWrap(true);
    m_message->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_apply = new QPushButton(tr("Apply"), this);
    m_apply->setObjectName(QStringLiteral("apply"));
    m_apply->setToolTip(tr("Send the edited values of this group as one atomic write"));
    m_revert = new QPushButton(tr("Revert"), this);
    m_revert->setObjectName(QStringLiteral("revert"));
    m_revert->setToolTip(tr("Drop the edits and show the values in force"));
    buttons->addWidget(m_message, 1);
    buttons->addWidget(m_revert);
    buttons->addWidget(m_apply);
    outer->addLayout(buttons);
    connect(m_apply, &QPushButton::clicked, this, [this] { (void)apply(); });
    connect(m_revert, &QPushButton::clicked, this, &ParamGroupBox::revert);
    setAngleUnit(AngleUnit::Radian);
    updateButtons();
}

QWidget* ParamGroupBox::rowWidget(ParamField* f) const {
    ParamChoice* c = m_choices.value(f, nullptr);
    return c != nullptr ? static_cast<QWidget*>(c) : f;
}

ParamChoice* ParamGroupBox::choice(protocol::ParamId id) const {
    ParamField* f = field(id);
    return f != nullptr ? m_choices.value(f, nullptr) : nullptr;
}

ParamField* ParamGroupBox::field(protocol::ParamId id) const {
    for (ParamField* f : m_fields) {
        if (f->info().id == id) {
            return f;
        }
    }
    return nullptr;
}

void ParamGroupBox::setLink(links::Link* link) {
    if (m_conn) {
        disconnect(m_conn);
    }
    m_link = link;
    m_request = 0;
    m_sent.clear();
    if (link != nullptr) {
        m_conn = connect(link, &links::Link::paramWriteFinished, this,
                         &ParamGroupBox::onWriteFinished);
    }
    for (ParamField* f : m_fields) {
        if (f->state() == ParamField::State::Pending) {
            f->markTimedOut(tr("link changed before the readback"));
        }
    }
    updateButtons();
}

void ParamGroupBox::setAngleUnit(AngleUnit u) {
    for (int i = 0; i < m_fields.size(); ++i) {
        ParamField* f = m_fields[i];
        f->setAngleUnit(u);
        auto* label = qobject_cast<QLabel*>(m_form->labelForField(rowWidget(f)));
        if (label != nullptr) {
            const QString unit = f->displayUnit();
            // plain words + symbol + unit, and a "?" that opens the guide at its section
            const ParamWords words = paramWords(f->info().id);
            QString text = paramLabel(f->info().id, QString::fromLatin1(f->info().name), unit).toHtmlEscaped();
            if (!words.anchor.isEmpty()) {
                text += QStringLiteral(" <a href=\"help:%1\">?</a>").arg(words.anchor);
            }
            label->setTextFormat(Qt::RichText);
            label->setText(text);
            label->setToolTip(f->toolTip());
        }
    }
}

void ParamGroupBox::setInactive(const QVector<protocol::ParamId>& ids, const QString& reason) {
    for (ParamField* f : m_fields) {
        const bool inactive = ids.contains(f->info().id);
        f->setEnabled(!inactive);
        rowWidget(f)->setEnabled(!inactive);
        if (QWidget* label = m_form->labelForField(rowWidget(f))) {
            label->setEnabled(!inactive);
        }
    }
    m_inactiveNote->setText(ids.isEmpty() ? QString() : tr("Greyed out: %1").arg(reason));
    m_inactiveNote->setVisible(!ids.isEmpty());
}

bool ParamGroupBox::hasEdits() const {
    for (const ParamField* f : m_fields) {
        if (f->hasEdit()) {
            return true;
        }
    }
    return false;
}

bool ParamGroupBox::canApply() const {
    if ((m_link == nullptr) || m_request != 0) {
        return false;
    }
    bool any = false;
    for (const ParamField* f : m_fields) {
        if (f->state() == ParamField::State::Invalid) {
            return false;
        }
        any = any || f->hasEdit();
    }
    return any;
}

bool ParamGroupBox::apply() {
    if (!canApply()) {
        if ((m_link == nullptr)) {
            showMessage(tr("not connected"), true);
        }
        return false;
    }
    links::ParamGroupWrite group;
    m_sent.clear();
    for (ParamField* f : m_fields) {
        if (f->hasEdit()) {
            group.push_back(links::ParamWrite{f->id(), *f->typedValue()});
            m_sent.push_back(f);
        }
    }
    for (ParamField* f : m_sent) {
        f->markPending();
    }
    showMessage(tr("sent, waiting for the readback..."), false);
    m_request = m_link->writeParams(group);
    updateButtons();
    return true;
}

void ParamGroupBox::revert() {
    for (ParamField* f : m_fields) {
        if (f->state() != ParamField::State::Pending) {
            f->revert();
        }
    }
    m_message->clear();
    updateButtons();
}

void ParamGroupBox::onWriteFinished(std::uint32_t requestId,
                                    const links::ParamWriteResult& result) {
    if (requestId != m_request || m_request == 0) {
        return;
    }
    m_request = 0;
    const QVector<ParamField*> sent = m_sent;
    m_sent.clear();
    if (result.timedOut) {
        const QString msg = tr("no answer from the firmware after %1 attempts")
                                .arg(result.attempts);
        for (ParamField* f : sent) {
            f->markTimedOut(msg);
        }
        showMessage(msg, true);
    } else {
        QStringList refused;
        for (const links::ParamResult& r : result.results) {
            for (ParamField* f : sent) {
                if (f->id() == r.id) {
                    f->applyResult(r);
                    if (f->state() == ParamField::State::Refused) {
                        refused << QStringLiteral("%1: %2").arg(QString::fromLatin1(f->info().name),
                                                               f->refusal());
                    }
                }
            }
        }
        // Fields the result did not mention (should not happen): back to edited.
        for (ParamField* f : sent) {
            if (f->state() == ParamField::State::Pending) {
                f->markTimedOut(tr("no readback for this parameter"));
            }
        }
        if (result.ok && refused.isEmpty()) {
            showMessage(result.appliedAt_s >= 0.0
                            ? tr("applied at t = %1 s").arg(result.appliedAt_s, 0, 'f', 3)
                            : tr("applied"),
                        false);
        } else {
            showMessage(tr("refused: %1")
                            .arg(refused.isEmpty() ? result.message : refused.join(QStringLiteral("; "))),
                        true);
        }
    }
    updateButtons();
    emit applyFinished(result.ok, m_message->text());
}

void ParamGroupBox::showMessage(const QString& text, bool error) {
    m_message->setText(text);
    m_message->setProperty("error", error);
    m_message->setStyleSheet(error ? QStringLiteral("color:#b71c1c;")
                                   : QStringLiteral("color:#2e7d32;"));
}

void ParamGroupBox::updateButtons() {
    m_apply->setEnabled(canApply());
    bool anyEdit = false;
    for (const ParamField* f : m_fields) {
        anyEdit = anyEdit || f->state() == ParamField::State::Edited ||
                  f->state() == ParamField::State::Invalid || f->state() == ParamField::State::Refused;
    }
    m_revert->setEnabled(anyEdit);
}

} // namespace rwp::ui
