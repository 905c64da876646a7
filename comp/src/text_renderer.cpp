// The label renderer. Glyphs come from FreeType at the requested pixel height, rendered to
// 8-bit coverage and blended in integers, so the same text gives the same bytes.
#include "text_renderer.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace lpe::comp {

namespace {

Diagnostic font_error(const std::string& font, const std::string& what) {
    return Diagnostic{Severity::Error, ErrorKind::BadFile, font + ": " + what, {}, {}};
}

// The code points of UTF-8 `text`. Each maximal ill-formed piece (a stray continuation byte,
// a truncated sequence, an overlong form, a surrogate, anything past U+10FFFF) is one U+FFFD,
// as Unicode's "best practice" for decoders says.
std::vector<char32_t> code_points(const std::string& text) {
    std::vector<char32_t> out;
    const std::size_t n = text.size();
    auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    for (std::size_t i = 0; i < n;) {
        const unsigned char c = byte(i);
        if (c < 0x80) {
            out.push_back(c);
            ++i;
            continue;
        }
        // The length and the range of the second byte (which rules out overlong forms,
        // surrogates and code points past U+10FFFF); continuation bytes are 80..BF.
        int length = 0;
        unsigned char low = 0x80, high = 0xBF;
        if (c >= 0xC2 && c <= 0xDF) {
            length = 2;
        } else if (c >= 0xE0 && c <= 0xEF) {
            length = 3;
            low = c == 0xE0 ? 0xA0 : 0x80;
            high = c == 0xED ? 0x9F : 0xBF;
        } else if (c >= 0xF0 && c <= 0xF4) {
            length = 4;
            low = c == 0xF0 ? 0x90 : 0x80;
            high = c == 0xF4 ? 0x8F : 0xBF;
        }
        char32_t cp = c & (length == 2 ? 0x1F : length == 3 ? 0x0F : 0x07);
        std::size_t k = 1;
        for (; length > 0 && k < std::size_t(length) && i + k < n; ++k) {
            const unsigned char b = byte(i + k);
            if (b < (k == 1 ? low : 0x80) || b > (k == 1 ? high : 0xBF)) {
                break;
            }
            cp = (cp << 6) | (b & 0x3F);
        }
        if (length > 0 && k == std::size_t(length)) {
            out.push_back(cp);
            i += k;
        } else {
            out.push_back(U'\uFFFD');
            i += std::max<std::size_t>(k, 1);  // the valid prefix, or the lone byte
        }
    }
    return out;
}

}  // namespace

struct TextRenderer::State {
    FT_Library library = nullptr;
    std::map<std::string, FT_Face> faces;

    Expected<FT_Face> face(const std::string& font, int size) {
        if (library == nullptr) {
            return font_error(font, "cannot start FreeType to draw text");
        }
        auto it = faces.find(font);
        if (it == faces.end()) {
            FT_Face f = nullptr;
            if (FT_New_Face(library, font.c_str(), 0, &f) != 0) {
                return font_error(font, "cannot load this font to draw text with");
            }
            it = faces.emplace(font, f).first;
        }
        if (FT_Set_Pixel_Sizes(it->second, 0, FT_UInt(std::max(size, 1))) != 0) {
            return font_error(font, "cannot size this font to " + std::to_string(size) + " pixels");
        }
        return it->second;
    }

    // The glyph index of a code point as drawn: controls as spaces, missing ones as '?'.
    static FT_UInt glyph(FT_Face f, char32_t cp) {
        if (cp < 0x20 || cp == 0x7F) {
            cp = U' ';
        }
        const FT_UInt index = FT_Get_Char_Index(f, FT_ULong(cp));
        return index != 0 ? index : FT_Get_Char_Index(f, FT_ULong('?'));
    }
};

TextRenderer::TextRenderer() : m_state(std::make_unique<State>()) {
    if (FT_Init_FreeType(&m_state->library) != 0) {
        m_state->library = nullptr;
    }
}

TextRenderer::~TextRenderer() {
    for (auto& [name, f] : m_state->faces) {
        FT_Done_Face(f);
    }
    if (m_state->library != nullptr) {
        FT_Done_FreeType(m_state->library);
    }
}

Expected<int> TextRenderer::width(const std::string& text, const std::string& font, int size) {
    Expected<FT_Face> f = m_state->face(font, size);
    if (!f) {
        return f.errors();
    }
    long pen = 0, right = 0;
    for (const char32_t cp : code_points(text)) {
        if (FT_Load_Glyph(*f, State::glyph(*f, cp), FT_LOAD_NO_BITMAP) != 0) {
            return font_error(font, "cannot load a glyph to measure text");
        }
        const FT_GlyphSlot g = (*f)->glyph;
        right = std::max(right, pen + long(g->metrics.horiBearingX + g->metrics.width + 63) / 64);
        pen += long(g->advance.x) / 64;
    }
    return int(right);
}

std::vector<Diagnostic> TextRenderer::draw(Rgb8Image& image,
                                           int x,
                                           int baseline,
                                           const std::string& text,
                                           const std::string& font,
                                           int size,
                                           const float colour[3],
                                           ClipBox clip) {
    Expected<FT_Face> f = m_state->face(font, size);
    if (!f) {
        return f.errors();
    }
    clip.x0 = std::max(clip.x0, 0), clip.y0 = std::max(clip.y0, 0);
    clip.x1 = std::min(clip.x1, image.width), clip.y1 = std::min(clip.y1, image.height);
    int ink[3];
    for (int c = 0; c < 3; ++c) {
        ink[c] = int(std::lround(std::clamp(colour[c], 0.0f, 1.0f) * 255.0f));
    }
    long pen = x;
    for (const char32_t cp : code_points(text)) {
        // Outlines rendered to 8-bit coverage; a font's embedded (possibly 1-bit) bitmaps are
        // not used.
        if (FT_Load_Glyph(*f, State::glyph(*f, cp), FT_LOAD_RENDER | FT_LOAD_NO_BITMAP) != 0) {
            return {font_error(font, "cannot draw a glyph")};
        }
        const FT_GlyphSlot g = (*f)->glyph;
        const FT_Bitmap& b = g->bitmap;
        if (b.rows > 0 && b.pixel_mode != FT_PIXEL_MODE_GRAY) {
            return {font_error(font, "draws glyphs in a bitmap format other than 8-bit grey")};
        }
        // A negative pitch stores rows bottom-up.
        const auto row_start = [&b](unsigned row) {
            const long pitch = b.pitch;
            return b.buffer + (pitch >= 0 ? long(row) * pitch : long(b.rows - 1 - row) * -pitch);
        };
        const long left = pen + g->bitmap_left, top = long(baseline) - g->bitmap_top;
        for (unsigned row = 0; row < b.rows; ++row) {
            const long y = top + long(row);
            if (y < clip.y0 || y >= clip.y1) {
                continue;
            }
            for (unsigned col = 0; col < b.width; ++col) {
                const long px = left + long(col);
                const int a = row_start(row)[col];
                if (px < clip.x0 || px >= clip.x1 || a == 0) {
                    continue;
                }
                std::uint8_t* out =
                    &image.rgb[3 * (std::size_t(y) * std::size_t(image.width) + std::size_t(px))];
                for (int c = 0; c < 3; ++c) {
                    out[c] = std::uint8_t((ink[c] * a + out[c] * (255 - a) + 127) / 255);
                }
            }
        }
        pen += long(g->advance.x) / 64;
    }
    return {};
}

}  // namespace lpe::comp
