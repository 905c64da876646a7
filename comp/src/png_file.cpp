// The PNG writer, with libpng's own error idiom: its error callback records the message and
// jumps back to the setjmp in write_rows (nothing with a destructor lives between the two).
#include "png_file.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

namespace lpe::comp {

namespace {

struct PngErrors {
    char message[256] = "";
    char warning[256] = "";  ///< the last warning: libpng often gives the reason there
};

void record_png_error(png_structp png, png_const_charp message) {
    auto* errors = static_cast<PngErrors*>(png_get_error_ptr(png));
    if (errors->warning[0] != '\0') {
        std::snprintf(errors->message, sizeof errors->message, "%.120s (%.120s)", message,
                      errors->warning);
    } else {
        std::snprintf(errors->message, sizeof errors->message, "%s", message);
    }
    png_longjmp(png, 1);
}

void record_png_warning(png_structp png, png_const_charp message) {
    auto* errors = static_cast<PngErrors*>(png_get_error_ptr(png));
    std::snprintf(errors->warning, sizeof errors->warning, "%s", message);
}

// The rows, written by libpng; false when it reported an error (then in `errors`).
bool write_rows(std::FILE* out,
                int width,
                int height,
                const std::vector<std::uint8_t>& rgb,
                PngErrors& errors) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &errors, record_png_error,
                                              record_png_warning);
    if (png == nullptr) {
        std::snprintf(errors.message, sizeof errors.message, "out of memory");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (info == nullptr) {
        png_destroy_write_struct(&png, nullptr);
        std::snprintf(errors.message, sizeof errors.message, "out of memory");
        return false;
    }
    if (setjmp(png_jmpbuf(png)) != 0) {  // libpng reported an error (record_png_error)
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_init_io(png, out);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) {
        png_write_row(png, &rgb[std::size_t(3) * std::size_t(width) * std::size_t(y)]);
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

std::optional<std::string> write_png_file(const std::string& file,
                                          int width,
                                          int height,
                                          const std::vector<std::uint8_t>& rgb) {
    std::FILE* out = std::fopen(file.c_str(), "wb");
    if (out == nullptr) {
        return "cannot create '" + file + "': " + std::strerror(errno);
    }
    PngErrors errors;
    const bool written = write_rows(out, width, height, rgb, errors);
    const bool flushed = std::fflush(out) == 0 && std::ferror(out) == 0;
    const bool closed = std::fclose(out) == 0;
    if (!written) {
        return std::string(errors.message);
    }
    if (!flushed || !closed) {
        return std::string("the disk write failed");
    }
    return std::nullopt;
}

}  // namespace lpe::comp
