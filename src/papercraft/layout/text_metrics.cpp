// Advance widths of DejaVu Sans 2.37 in font units (2048 per em), measured with Cairo.
#include "papercraft/layout/text_metrics.hpp"

#include <cstdint>

namespace papercraft {

namespace {

// Decodes one UTF-8 code point starting at text[i] and advances i; invalid bytes give U+FFFD.
char32_t next_code_point(std::string_view text, size_t& i) {
    const auto byte = [&](size_t k) { return static_cast<uint8_t>(text[k]); };
    const uint8_t b0 = byte(i);
    int extra = 0;
    char32_t cp = 0;
    if (b0 < 0x80) {
        cp = b0;
    } else if ((b0 & 0xE0) == 0xC0) {
        cp = b0 & 0x1F;
        extra = 1;
    } else if ((b0 & 0xF0) == 0xE0) {
        cp = b0 & 0x0F;
        extra = 2;
    } else if ((b0 & 0xF8) == 0xF0) {
        cp = b0 & 0x07;
        extra = 3;
    } else {
        ++i;
        return 0xFFFD;
    }
    ++i;
    for (int k = 0; k < extra; ++k) {
        if (i >= text.size() || (byte(i) & 0xC0) != 0x80) return 0xFFFD;
        cp = (cp << 6) | (byte(i) & 0x3F);
        ++i;
    }
    return cp;
}

int advance_units(char32_t c) {
    if (c >= U'0' && c <= U'9') return 1303;
    switch (c) {
        case U' ': return 651;
        case U's': return 1067;
        case U'c': return 1126;
        case U'a': return 1255;
        case U'b': return 1300;
        case U'p': return 1300;
        case U'x': return 1212;
        case U'S': return 1300;
        case U'C': return 1430;
        case U'.': return 651;
        case U'-': return 739;
        case U'/': return 690;
        case U':': return 690;
        case U'(': return 799;
        case U')': return 799;
        case U'#': return 1716;
        case U'?': return 1087;
        case U'\u00B7': return 651;   // middle dot
        case U'\u2192': return 1716;  // rightwards arrow
        default: return 2048;
    }
}

}  // namespace

double text_width_em(std::string_view utf8) {
    long units = 0;
    for (size_t i = 0; i < utf8.size();) units += advance_units(next_code_point(utf8, i));
    return static_cast<double>(units) / 2048.0;
}

}  // namespace papercraft
