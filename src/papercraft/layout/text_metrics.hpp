#pragma once
/// Text extents of the labels, without a font library: the advance widths of DejaVu Sans (the
/// font the page writers draw with) for the characters labels use. The render tests check this
/// table against Cairo's measurement of the installed font.

#include <string_view>

namespace papercraft {

/// Advance width of a UTF-8 string in DejaVu Sans, in em (multiply by the font size). Characters
/// outside the table count 1 em (wider than any label character).
double text_width_em(std::string_view utf8);

/// Ink extents of digits and the label characters above (top) and below (bottom) the baseline,
/// in em: every label's ink lies in [baseline − top, baseline + bottom].
inline constexpr double kTextTopEm = 0.75;
inline constexpr double kTextBottomEm = 0.02;
/// The baseline lies this far below the middle of the ink box (in the text's "down" direction);
/// writers anchor a label at its box centre with it.
inline constexpr double kBaselineBelowCenterEm = (kTextTopEm - kTextBottomEm) / 2.0;
/// Padding added around the ink box of a label's box, in em.
inline constexpr double kLabelPadEm = 0.08;

}  // namespace papercraft
