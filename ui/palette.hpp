#pragma once
/// The colours of the window and the plots: the Okabe-Ito palette (distinguishable with the
/// common colour-vision deficiencies), and the colour of each state. Colour never carries
/// meaning alone: pills carry a word and a symbol, plotted series a dash style or a shape.
/// Qt Gui only.

#include <QColor>

namespace rwp::ui::palette {

// Okabe & Ito (2008), "Color Universal Design".
inline QColor black() { return {0x00, 0x00, 0x00}; }
inline QColor orange() { return {0xE6, 0x9F, 0x00}; }
inline QColor skyBlue() { return {0x56, 0xB4, 0xE9}; }
inline QColor bluishGreen() { return {0x00, 0x9E, 0x73}; }
inline QColor yellow() { return {0xF0, 0xE4, 0x42}; }
inline QColor blue() { return {0x00, 0x72, 0xB2}; }
inline QColor vermillion() { return {0xD5, 0x5E, 0x00}; }
inline QColor reddishPurple() { return {0xCC, 0x79, 0xA7}; }
inline QColor grey() { return {0x6E, 0x6E, 0x6E}; }

// States (pill backgrounds: white bold text on them stays readable).
inline QColor good() { return {0x00, 0x6E, 0x50}; }    ///< bluish green, darkened: connected, armed
inline QColor busy() { return {0xA0, 0x5A, 0x00}; }    ///< orange, darkened: connecting
inline QColor bad() { return {0xB0, 0x3C, 0x00}; }     ///< vermillion, darkened: fault, lost
inline QColor idle() { return {0x5A, 0x64, 0x6E}; }    ///< grey: no link, disarmed

} // namespace rwp::ui::palette
