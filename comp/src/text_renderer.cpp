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

// The code points of UTF-8 `text`; a malformed sequence is one U+FFFD.
std::vector<char32_t> code_points(const std::string& text) {
    std::vector<char32_t> out;
    for (std::size_t i = 0; i < text.size();) {
        const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
        const unsigned char c = byte(i);
        const int length = c < 0x80           ? 1
                           : (c >> 5) == 0x6  ? 2
                           : (c >> 4) == 0xE  ? 3
                           : (c >> 3) == 0x1E ? 4
                                              : 0;
        bool valid = length > 0 && i + std::size_t(length) <= text.size();
        char32_t cp = length == 1 ? c : length == 2 ? c & 0x1F : length == 3 ? c & 0x0F : c & 0x07;
        for (int k = 1; valid && k < length; ++k) {
            valid = (byte(i + std::size_t(k)) & 0xC0) == 0x80;
            cp = (cp << 6) | (byte(i + std::size_t(k)) & 0x3F);
        }
        out.push_back(valid ? cp : U'\uFFFD');
        i += valid ? std::size_t(length) : 1;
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
        if (FT_Load_Glyph(*f, State::glyph(*f, cp), FT_LOAD_DEFAULT) != 0) {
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
        if (FT_Load_Glyph(*f, State::glyph(*f, cp), FT_LOAD_RENDER) != 0) {
            return {font_error(font, "cannot draw a glyph")};
        }
        const FT_GlyphSlot g = (*f)->glyph;
        const FT_Bitmap& b = g->bitmap;
        const long left = pen + g->bitmap_left, top = long(baseline) - g->bitmap_top;
        for (unsigned row = 0; row < b.rows; ++row) {
            const long y = top + long(row);
            if (y < clip.y0 || y >= clip.y1) {
                continue;
            }
            for (unsigned col = 0; col < b.width; ++col) {
                const long px = left + long(col);
                const int a = b.buffer[long(row) * b.pitch + col];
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
