// Display pictures as files: PNGs of 8-bit images, and a contact sheet showing every layer as a
// labelled thumbnail.
//
// Conventions: pictures are display-referred Rgb8Image values (ColourConfig::to_display makes
// them); nothing here changes colours. The same inputs give the same bytes.
#pragma once

#include "comp/image.h"
#include "lpe/diagnostic.h"

#include <string>
#include <vector>

namespace lpe::comp {

/// Writes `image` as an 8-bit RGB PNG, first to a temporary file in the same directory, then
/// renamed over `path`; a failure leaves no partial file and an earlier `path` untouched.
/// Returns BadFile errors naming `path`, empty on success.
std::vector<Diagnostic> write_png(const std::string& path, const Rgb8Image& image);

/// One thumbnail of a contact sheet.
struct ContactTile {
    std::string title;             ///< the layer name, in bold
    std::string caption;           ///< its expression, smaller, cut with "..." when too wide
    Rgb8Image image;               ///< the full picture; the sheet scales it down
    std::string description = {};  ///< optional third line, as small as the caption
};

/// How a contact sheet is laid out. The sheet is a grid of `columns` × ceil(n / columns) cells
/// (columns 0 means ceil(sqrt(n))), `gap` pixels between cells and around the grid. A W × H
/// image becomes a thumbnail w = min(W, max_tile_width) wide and max(1, round(H · w / W)) high.
/// Every cell is cell_width = max(min_tile_width, widest thumbnail) wide and holds an image area
/// as high as the highest thumbnail, then a label band `label_height` high (plus one caption line
/// and an inset when any tile has a description). So the sheet is
///     gap + columns · (cell_width + gap)  by  gap + rows · (image area + label_height + gap).
struct ContactSheetOptions {
    int columns = 0;
    int max_tile_width = 320;  ///< pixels; wider images are scaled down, keeping their aspect
    int min_tile_width = 160;  ///< pixels; narrow thumbnails still get room for their label
    int gap = 8;               ///< pixels
    int label_height = 40;     ///< pixels: the title line and the caption line
    int title_size = 14;       ///< nominal font height in pixels
    int caption_size = 11;     ///< nominal font height in pixels
    /// Where DejaVuSans.ttf and DejaVuSans-Bold.ttf are (Debian's fonts-dejavu-core).
    std::string font_directory = "/usr/share/fonts/truetype/dejavu";
};

/// Lays `tiles` out in order, row by row, on a dark background: each thumbnail centred in its
/// image area, its title and caption on a dark-grey band below. Thumbnails average the source
/// pixels each of their pixels covers. Labels are UTF-8, drawn with FreeType; a character the
/// font lacks is shown as '?'. No tiles gives an empty (0 × 0) picture. When neither
/// font is in `font_directory`, or one cannot be drawn, the result is a BadFile error.
Expected<Rgb8Image> contact_sheet(const std::vector<ContactTile>& tiles,
                                  const ContactSheetOptions& options = {});

}  // namespace lpe::comp
