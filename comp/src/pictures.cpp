// PNG output (libpng) and contact sheets (labels drawn with FreeType).
#include "comp/pictures.h"

#include "png_file.h"
#include "text_renderer.h"

#include "lpe/output_file.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <utility>

namespace lpe::comp {

namespace {

using Colour8 = std::array<std::uint8_t, 3>;

constexpr Colour8 kSheetColour{24, 24, 24};
constexpr Colour8 kBandColour{64, 64, 64};
constexpr float kTitleColour[3] = {0.94f, 0.94f, 0.94f};
constexpr float kCaptionColour[3] = {0.70f, 0.70f, 0.70f};
constexpr int kTextInset = 6;  // pixels from the band's left edge and between lines

Diagnostic bad_file(std::string message) {
    return Diagnostic{Severity::Error, ErrorKind::BadFile, std::move(message), {}, {}};
}

// ---- thumbnails -------------------------------------------------------------------------------

struct Size {
    int width = 0;
    int height = 0;
};

Size thumbnail_size(const Rgb8Image& image, int max_width) {
    if (image.width <= 0 || image.height <= 0) {
        return {};
    }
    const long long w = std::min(image.width, std::max(max_width, 1));
    const long long h = (2 * image.height * w + image.width) / (2LL * image.width);  // rounded
    return {int(w), std::max(1, int(h))};
}

// The source pixels [begin, end) that thumbnail pixel `i` of `n` covers, never empty.
std::pair<int, int> footprint(int i, int n, int source_n) {
    const int begin = int(std::int64_t(i) * source_n / n);
    const int end = int(std::int64_t(i + 1) * source_n / n);
    return {begin, std::max(end, begin + 1)};
}

// Writes `source` scaled to `size` at (x0, y0) of `sheet`: each pixel is the rounded mean of the
// source pixels it covers (a box filter, in integers, so exact and free of ringing).
void draw_thumbnail(const Rgb8Image& source, Size size, int x0, int y0, Rgb8Image& sheet) {
    for (int y = 0; y < size.height; ++y) {
        const auto [sy0, sy1] = footprint(y, size.height, source.height);
        for (int x = 0; x < size.width; ++x) {
            const auto [sx0, sx1] = footprint(x, size.width, source.width);
            std::uint32_t sum[3] = {0, 0, 0};
            for (int sy = sy0; sy < sy1; ++sy) {
                const std::uint8_t* row = &source.rgb[3 * (std::size_t(sy) * source.width)];
                for (int sx = sx0; sx < sx1; ++sx) {
                    for (int c = 0; c < 3; ++c) {
                        sum[c] += row[3 * sx + c];
                    }
                }
            }
            const std::uint32_t count = std::uint32_t((sy1 - sy0) * (sx1 - sx0));
            std::uint8_t* out = &sheet.rgb[3 * (std::size_t(y0 + y) * sheet.width + (x0 + x))];
            for (int c = 0; c < 3; ++c) {
                out[c] = std::uint8_t((sum[c] + count / 2) / count);
            }
        }
    }
}

void fill(Rgb8Image& sheet, int x0, int y0, Size size, Colour8 colour) {
    for (int y = y0; y < y0 + size.height; ++y) {
        for (int x = x0; x < x0 + size.width; ++x) {
            std::copy(colour.begin(), colour.end(),
                      &sheet.rgb[3 * (std::size_t(y) * sheet.width + x)]);
        }
    }
}

// ---- labels -----------------------------------------------------------------------------------

struct Fonts {
    std::string title;
    std::string caption;
};

// The bold and regular DejaVu Sans; either stands in for the other when only one is installed.
Expected<Fonts> find_fonts(const std::string& directory) {
    const std::filesystem::path dir(directory);
    std::error_code ec;
    const std::filesystem::path bold = dir / "DejaVuSans-Bold.ttf";
    const std::filesystem::path regular = dir / "DejaVuSans.ttf";
    const bool has_bold = std::filesystem::is_regular_file(bold, ec);
    const bool has_regular = std::filesystem::is_regular_file(regular, ec);
    if (!has_bold && !has_regular) {
        Diagnostic d = bad_file(directory + ": no DejaVuSans.ttf or DejaVuSans-Bold.ttf to draw "
                                            "the contact sheet's labels with");
        d.notes.emplace_back("Debian installs them with the package fonts-dejavu-core");
        return d;
    }
    return Fonts{(has_bold ? bold : regular).string(), (has_regular ? regular : bold).string()};
}

// `text` on one line: line breaks and tabs become spaces (the renderer draws any other
// control character as a space too).
std::string one_line(const std::string& text) {
    std::string out = text;
    std::replace_if(
        out.begin(), out.end(), [](char c) { return c == '\n' || c == '\r' || c == '\t'; }, ' ');
    return out;
}

// `text` cut to its longest prefix that fits `max_width` pixels with "..." appended.
Expected<std::string> fit_text(TextRenderer& renderer,
                               const std::string& text,
                               int size,
                               const std::string& font,
                               int max_width) {
    if (text.empty()) {
        return text;
    }
    Expected<int> full = renderer.width(text, font, size);
    if (!full) {
        return full.errors();
    }
    if (*full <= max_width) {
        return text;
    }
    // Binary search for the longest prefix that still fits with the ellipsis: widths only grow
    // as characters are added. Prefixes end before a UTF-8 continuation byte.
    const std::string ellipsis = "...";
    auto starts_character = [&](std::size_t i) {
        return i >= text.size() || (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80;
    };
    std::size_t fits = 0, too_many = text.size();
    while (too_many - fits > 1) {
        std::size_t mid = (fits + too_many) / 2;
        while (mid > fits && !starts_character(mid)) {
            --mid;
        }
        if (mid == fits) {
            break;
        }
        Expected<int> w = renderer.width(text.substr(0, mid) + ellipsis, font, size);
        if (!w) {
            return w.errors();
        }
        (*w <= max_width ? fits : too_many) = mid;
    }
    return text.substr(0, fits) + ellipsis;
}

struct Label {
    const std::string& text;
    const std::string& font;
    int size;
    const float* colour;
};

// Draws `label` with its baseline at (x, y), clipped to `band`.
std::vector<Diagnostic> draw_text(TextRenderer& renderer,
                                  Rgb8Image& sheet,
                                  int x,
                                  int y,
                                  const Label& label,
                                  int max_width,
                                  ClipBox band) {
    Expected<std::string> fitted =
        fit_text(renderer, one_line(label.text), label.size, label.font, max_width);
    if (!fitted) {
        return fitted.errors();
    }
    if (fitted->empty()) {
        return {};
    }
    return renderer.draw(sheet, x, y, *fitted, label.font, label.size, label.colour, band);
}

}  // namespace

std::vector<Diagnostic> write_png(const std::string& path, const Rgb8Image& image) {
    auto failure = [&](const std::string& why) {
        return std::vector<Diagnostic>{bad_file(path + ": cannot write the PNG: " + why)};
    };
    if (image.width <= 0 || image.height <= 0) {
        return failure("the picture is empty");
    }
    LPE_CHECK_EQ(image.rgb.size(), std::size_t(3) * image.width * image.height);

    if (const std::optional<std::string> problem = output_path_problem(path)) {
        return std::vector<Diagnostic>{bad_file(path + ": " + *problem)};
    }
    const std::filesystem::path temporary = temporary_output_path(path, ".partial.png");
    std::error_code ec;
    if (const std::optional<std::string> why =
            write_png_file(temporary.string(), image.width, image.height, image.rgb)) {
        std::filesystem::remove(temporary, ec);
        return failure(*why);
    }
    if (const std::optional<std::string> why = move_into_place(temporary, path)) {
        return failure(*why);
    }
    return {};
}

Expected<Rgb8Image> contact_sheet(const std::vector<ContactTile>& tiles,
                                  const ContactSheetOptions& options) {
    const int n = int(tiles.size());
    if (n == 0) {
        return Rgb8Image{};
    }
    Expected<Fonts> fonts = find_fonts(options.font_directory);
    if (!fonts) {
        return fonts.errors();
    }

    // The grid: columns, rows and one cell size for all tiles (see ContactSheetOptions).
    int columns = options.columns;
    if (columns <= 0) {
        columns = 1;
        while (columns * columns < n) {
            ++columns;
        }
    }
    columns = std::min(columns, n);
    const int rows = (n + columns - 1) / columns;
    std::vector<Size> thumbs;
    int cell_width = std::max(options.min_tile_width, 1), image_height = 0;
    for (const ContactTile& tile : tiles) {
        LPE_CHECK_EQ(tile.image.rgb.size(), std::size_t(3) * tile.image.width * tile.image.height);
        thumbs.push_back(thumbnail_size(tile.image, options.max_tile_width));
        cell_width = std::max(cell_width, thumbs.back().width);
        image_height = std::max(image_height, thumbs.back().height);
    }
    // A third line for descriptions, when any tile has one.
    bool described = false;
    for (const ContactTile& tile : tiles) {
        described = described || !tile.description.empty();
    }
    const int gap = std::max(options.gap, 0),
              label_height = std::max(options.label_height, 0)
                             + (described ? options.caption_size + kTextInset : 0);
    const int cell_height = image_height + label_height;
    Rgb8Image sheet(gap + columns * (cell_width + gap), gap + rows * (cell_height + gap));
    fill(sheet, 0, 0, {sheet.width, sheet.height}, kSheetColour);

    TextRenderer renderer;
    for (int i = 0; i < n; ++i) {
        const int x = gap + (i % columns) * (cell_width + gap);
        const int y = gap + (i / columns) * (cell_height + gap);
        const Size thumb = thumbs[std::size_t(i)];
        draw_thumbnail(tiles[std::size_t(i)].image, thumb, x + (cell_width - thumb.width) / 2,
                       y + (image_height - thumb.height) / 2, sheet);

        // The label band: title, then caption, each cut to the cell's width.
        const int band_y = y + image_height;
        fill(sheet, x, band_y, {cell_width, label_height}, kBandColour);
        const ClipBox band{x, band_y, x + cell_width, band_y + label_height};
        const int text_width = cell_width - 2 * kTextInset;
        const int title_baseline = band_y + kTextInset / 2 + options.title_size;
        const int caption_baseline = title_baseline + kTextInset + options.caption_size;
        const Label title{tiles[std::size_t(i)].title, fonts->title, options.title_size,
                          kTitleColour};
        const Label caption{tiles[std::size_t(i)].caption, fonts->caption, options.caption_size,
                            kCaptionColour};
        const Label description{tiles[std::size_t(i)].description, fonts->caption,
                                options.caption_size, kCaptionColour};
        const int description_baseline = caption_baseline + kTextInset + options.caption_size;
        for (const auto& [label, baseline] :
             {std::pair{title, title_baseline}, std::pair{caption, caption_baseline},
              std::pair{description, description_baseline}}) {
            if (label.text.empty()) {
                continue;
            }
            std::vector<Diagnostic> errors =
                draw_text(renderer, sheet, x + kTextInset, baseline, label, text_width, band);
            if (!errors.empty()) {
                return errors;
            }
        }
    }
    return sheet;
}

}  // namespace lpe::comp
