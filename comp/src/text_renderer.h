// Drawing labels into 8-bit pictures with FreeType: one line of UTF-8 text, pen on a baseline,
// anti-aliased glyphs blended over what is there, clipped to a box.
#pragma once

#include "comp/image.h"
#include "lpe/diagnostic.h"

#include <memory>
#include <string>

namespace lpe::comp {

struct ClipBox {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< [x0, x1) x [y0, y1)
};

class TextRenderer {
public:
    TextRenderer();
    ~TextRenderer();
    TextRenderer(const TextRenderer&) = delete;
    TextRenderer& operator=(const TextRenderer&) = delete;

    /// The pixels from the pen's start to the right edge of the last glyph's ink, `size` pixels
    /// being the font's nominal height. An error names the font when it cannot be loaded.
    Expected<int> width(const std::string& text, const std::string& font, int size);
    /// Draws `text` with its pen starting at (x, baseline), in `colour` (0 to 1), only inside
    /// `clip`. Characters the font lacks are drawn as '?', control characters as spaces.
    std::vector<Diagnostic> draw(Rgb8Image& image,
                                 int x,
                                 int baseline,
                                 const std::string& text,
                                 const std::string& font,
                                 int size,
                                 const float colour[3],
                                 ClipBox clip);

private:
    struct State;
    std::unique_ptr<State> m_state;
};

}  // namespace lpe::comp
