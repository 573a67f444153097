#include "ui/units.hpp"

#include <QLocale>
#include <QRegularExpression>

#include <cmath>

namespace rwp::ui {

double angleFactor(AngleUnit u) { return u == AngleUnit::Degree ? kDegPerRad : 1.0; }

QString angleName(AngleUnit u) {
    return u == AngleUnit::Degree ? QStringLiteral("deg") : QStringLiteral("rad");
}

int radianExponent(const QString& unit) {
    const qsizetype slash = unit.indexOf(QLatin1Char('/'));
    const QString num = slash < 0 ? unit : unit.left(slash);
    const QString den = slash < 0 ? QString() : unit.mid(slash + 1);
    auto power = [](const QString& part) {
        static const QRegularExpression re(QStringLiteral("\\brad(\\^(\\d+))?\\b"));
        const QRegularExpressionMatch m = re.match(part);
        if (!m.hasMatch()) {
            return 0;
        }
        return m.captured(2).isEmpty() ? 1 : m.captured(2).toInt();
    };
    return power(num) - power(den);
}

double unitFactor(const QString& unit, AngleUnit u) {
    const int e = radianExponent(unit);
    return std::pow(angleFactor(u), static_cast<double>(e));
}

QString unitLabel(const QString& unit, AngleUnit u) {
    if (u == AngleUnit::Radian) {
        return unit;
    }
    QString s = unit;
    s.replace(QRegularExpression(QStringLiteral("\\brad\\b")), QStringLiteral("deg"));
    return s;
}

QString formatValue(double v) {
    if (!std::isfinite(v)) {
        return QStringLiteral("nan");
    }
    QString s = QString::number(v, 'g', 6);
    return s;
}

bool parseValue(const QString& text, double* out) {
    QString t = text.trimmed();
    if (t.isEmpty()) {
        return false;
    }
    t.replace(QLatin1Char(','), QLatin1Char('.'));
    bool ok = false;
    const double v = QLocale::c().toDouble(t, &ok);
    if (!ok || !std::isfinite(v)) {
        return false;
    }
    *out = v;
    return true;
}

} // namespace rwp::ui
