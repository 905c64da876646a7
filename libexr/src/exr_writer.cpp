// The EXR writer. It reproduces, byte for byte, the files OpenImageIO wrote for lpe before it
// (its header attributes, zlib level 4), less the capture date OpenImageIO always added.
#include "exr/exr_writer.h"

#include "lpe/output_file.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <system_error>
#include <thread>

namespace lpe::exr {

void set_exr_threads(int threads) {
    // OpenEXR's thread pool is process-wide, so it is sized once; the bytes written and the
    // pixels read are the same for any count.
    static std::once_flag pool_once;
    const int workers = threads > 0 ? threads : int(std::thread::hardware_concurrency());
    std::call_once(pool_once, [workers] { Imf::setGlobalThreadCount(std::max(workers, 1)); });
}

namespace {

Imf::Header make_header(const ExrImage& image) {
    const Imath::Box2i display(
        {image.full_x0, image.full_y0},
        {image.full_x0 + image.full_width - 1, image.full_y0 + image.full_height - 1});
    const Imath::Box2i data({image.x0, image.y0}, {image.x1 - 1, image.y1 - 1});
    Imf::Header header(display, data, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y,
                       Imf::ZIP_COMPRESSION);
    header.zipCompressionLevel() = 4;  // OpenImageIO's choice, kept for the same bytes
    const Imf::PixelType type = image.half ? Imf::HALF : Imf::FLOAT;
    for (const std::string& name : image.channels) {
        header.channels().insert(name, Imf::Channel(type));
    }
    // Rec.709 primaries, D65 white: what lpe's RGB means, for readers without OCIO.
    Imf::addChromaticities(header, Imf::Chromaticities({0.64f, 0.33f}, {0.30f, 0.60f},
                                                       {0.15f, 0.06f}, {0.3127f, 0.3290f}));
    // No capDate: the same image must give the same bytes (the project's determinism rule),
    // and the date a file was written is on the file already.
    for (const auto& [name, value] : image.ints) {
        header.insert(name, Imf::IntAttribute(value));
    }
    for (const auto& [name, value] : image.strings) {
        header.insert(name, Imf::StringAttribute(value));
    }
    return header;
}

// Writes the pixels to `file`, in blocks of rows so that `progress` sees them go. Returns why
// it failed.
std::optional<std::string> write_pixels(const std::filesystem::path& file,
                                        const ExrImage& image,
                                        const ProgressFn& progress) {
    // OpenEXR compresses blocks of lines in its global thread pool.
    set_exr_threads(image.threads);

    // OpenEXR converts between pixel types when reading, not when writing: half channels need
    // half values. Halves end at 65504 and anything larger would become infinity, which no
    // compositing operation survives (a grade makes it NaN); a lamp seen directly exceeds it,
    // so values are clamped to the largest finite half (then rounded to nearest even).
    std::vector<Imath::half> halves;
    if (image.half) {
        constexpr float kHalfMax = 65504.0f;
        halves.reserve(image.pixels.size());
        for (const float v : image.pixels) {
            halves.emplace_back(std::clamp(v, -kHalfMax, kHalfMax));
        }
    }
    const Imf::PixelType type = image.half ? Imf::HALF : Imf::FLOAT;
    const char* base = image.half ? reinterpret_cast<const char*>(halves.data())
                                  : reinterpret_cast<const char*>(image.pixels.data());
    const std::size_t value_size = image.half ? sizeof(Imath::half) : sizeof(float);

    const Imath::Box2i data({image.x0, image.y0}, {image.x1 - 1, image.y1 - 1});
    const std::size_t x_stride = image.channels.size() * value_size;
    const std::size_t y_stride = x_stride * std::size_t(data.max.x - data.min.x + 1);
    Imf::FrameBuffer buffer;
    for (std::size_t c = 0; c < image.channels.size(); ++c) {
        buffer.insert(image.channels[c],
                      Imf::Slice::Make(type, base + c * value_size, data, x_stride, y_stride));
    }
    std::ofstream stream(file, std::ios::binary | std::ios::trunc);
    if (!stream) {
        return "cannot create '" + file.string() + "': " + std::strerror(errno);
    }
    try {
        // OpenEXR refuses some attributes (an empty name, a name given two types) by throwing,
        // so the header is built in here too.
        const Imf::Header header = make_header(image);
        // The line offset table is written when the OutputFile is destroyed, which swallows
        // errors; the stream's state still shows them.
        Imf::StdOFStream exr_stream(stream, file.c_str());
        Imf::OutputFile out(exr_stream, header, Imf::globalThreadCount());
        out.setFrameBuffer(buffer);
        // Blocks of 16 lines (a zip block) per thread at a time: every thread has work, and a
        // watcher hears of each block. The bytes do not depend on the block size.
        const int rows = data.max.y - data.min.y + 1;
        const int block = 16 * std::max(Imf::globalThreadCount(), 1);
        for (int done = 0; done < rows;) {
            const int n = std::min(block, rows - done);
            out.writePixels(n);
            done += n;
            if (progress) {
                progress(std::uint64_t(done), std::uint64_t(rows));
            }
        }
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
    stream.close();
    if (!stream) {
        return std::string("the disk write failed");
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::string> write_exr_image(const std::string& path,
                                           const ExrImage& image,
                                           const ProgressFn& progress) {
    if (const std::optional<std::string> problem = output_path_problem(path)) {
        return problem;
    }
    const std::filesystem::path temporary = temporary_output_path(path, ".partial.exr");
    if (const std::optional<std::string> problem = write_pixels(temporary, image, progress)) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        return "cannot write: " + *problem;
    }
    return move_into_place(temporary, path);
}

}  // namespace lpe::exr
