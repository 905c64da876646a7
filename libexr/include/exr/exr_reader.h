// Reading the flat parts of any OpenEXR file as float channels, with the header attributes a
// reader of layers needs: what lpe-comp takes in from lpe and from other renderers.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lpe::exr {

struct ExrPart {
    std::string name;                     ///< the part's `name` attribute ("" when it has none)
    int full_x0 = 0, full_y0 = 0;         ///< the display window's top-left corner
    int full_width = 0, full_height = 0;  ///< the display window's size
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;   ///< the data window [x0, x1) x [y0, y1)
    bool deep = false;                    ///< a deep part: no pixels read
    std::vector<std::string> channels;    ///< in the file's (alphabetical) order
    /// The data window's rows, channels.size() values a pixel, half converted to float. Empty
    /// for a deep part.
    std::vector<float> pixels;
    /// Channels not read: subsampled ones (fewer pixels than the window) and uint ones (ids).
    std::vector<std::string> set_aside;
    std::map<std::string, std::string> strings;        ///< string attributes
    std::map<std::string, int> ints;                   ///< int attributes
    std::optional<std::vector<float>> chromaticities;  ///< red, green, blue, white (x, y) each
};

/// Reads every part of the file (a tiled or mipmapped part: its full-resolution level). Returns
/// why it cannot, as one phrase to follow the file's name ("is truncated: rows 37 to 63 of part
/// 0 are missing (the file ends at byte 600)"; also missing, empty, not an EXR, damaged), or
/// nothing.
std::optional<std::string> read_exr_parts(const std::string& path, std::vector<ExrPart>& parts);

}  // namespace lpe::exr
