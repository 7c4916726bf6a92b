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

// Printable ASCII, U+0020 to U+007E.
constexpr int kAscii[95] = {
    651,  821,  942,  1716, 1303, 1946, 1597, 563,  799,  799,  1024, 1716, 651,  739,  651,  690,
    1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 690,  690,  1716, 1716, 1716, 1087,
    2048, 1401, 1405, 1430, 1577, 1294, 1178, 1587, 1540, 604,  604,  1343, 1141, 1767, 1532, 1612,
    1235, 1612, 1423, 1300, 1251, 1499, 1401, 2025, 1403, 1251, 1403, 799,  690,  799,  1716, 1024,
    1024, 1255, 1300, 1126, 1300, 1260, 721,  1300, 1298, 569,  569,  1186, 569,  1995, 1298, 1253,
    1300, 1300, 842,  1067, 803,  1298, 1212, 1675, 1212, 1212, 1075, 1303, 690,  1303, 1716};

int advance_units(char32_t c) {
    if (c >= 0x20 && c <= 0x7E) return kAscii[c - 0x20];
    switch (c) {
        case U'\u00B7':
            return 651;  // middle dot
        case U'\u2192':
            return 1716;  // rightwards arrow
        case U'\u2014':
            return 2048;  // em dash
        default:
            return 2048;
    }
}

}  // namespace

double text_width_em(std::string_view utf8) {
    long units = 0;
    for (size_t i = 0; i < utf8.size();) units += advance_units(next_code_point(utf8, i));
    return static_cast<double>(units) / 2048.0;
}

}  // namespace papercraft
