#pragma once
/// Display units. Every angle (and every unit with "rad" in it) is shown either in radians or
/// in degrees, consistently across plots, fields and tables. Values are stored and sent in the
/// parameter table's SI unit; conversion happens only at the display boundary.

#include <QString>

namespace rwp::ui {

/// How angles are shown.
enum class AngleUnit { Radian = 0, Degree = 1 };

/// Degrees per radian [deg/rad].
inline constexpr double kDegPerRad = 57.295779513082320876798;

/// Factor from radians to the display unit (1 or 180/pi) [unit/rad].
[[nodiscard]] double angleFactor(AngleUnit u);
/// "rad" or "deg".
[[nodiscard]] QString angleName(AngleUnit u);

/// Power of "rad" in a unit string of the parameter table: "rad" -> 1, "rad/s" -> 1,
/// "duty/rad" -> -1, "duty s/rad" -> -1, "1/rad^2" -> -2, "s" -> 0.
[[nodiscard]] int radianExponent(const QString& unit);
/// Factor from the SI unit to the display unit: angleFactor^radianExponent(unit).
[[nodiscard]] double unitFactor(const QString& unit, AngleUnit u);
/// The unit string as displayed ("rad" replaced by "deg" in degree mode).
[[nodiscard]] QString unitLabel(const QString& unit, AngleUnit u);

/// Compact number text for fields: up to 6 significant digits, no trailing zeros ("55",
/// "0.001", "-3.906", "1e-05").
[[nodiscard]] QString formatValue(double v);
/// Parses a field's text (C locale, also accepts ',' as decimal point). @return false if empty
/// or not a finite number.
[[nodiscard]] bool parseValue(const QString& text, double* out);

} // namespace rwp::ui
