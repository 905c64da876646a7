// Writing an 8-bit RGB PNG through libpng.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lpe::comp {

/// Writes `rgb` (width x height pixels, 3 bytes each, rows top to bottom) to `file` as it is:
/// no gamma, time or text chunks, so the same pixels give the same bytes. Returns why it
/// failed, or nothing.
std::optional<std::string> write_png_file(const std::string& file,
                                          int width,
                                          int height,
                                          const std::vector<std::uint8_t>& rgb);

}  // namespace lpe::comp
