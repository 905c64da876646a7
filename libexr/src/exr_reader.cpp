// The EXR reader: OpenEXR's multi-part API, which also reads single-part scanline and tiled
// files. Pixels are read part by part into float slices; OpenEXR converts half and uint.
#include "exr/exr_reader.h"

#include "exr/exr_writer.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfChromaticitiesAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>

namespace lpe::exr {

namespace {

void read_attributes(const Imf::Header& header, ExrPart& part) {
    for (auto it = header.begin(); it != header.end(); ++it) {
        const Imf::Attribute& a = it.attribute();
        if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&a)) {
            part.strings[it.name()] = s->value();
        } else if (const auto* i = dynamic_cast<const Imf::IntAttribute*>(&a)) {
            part.ints[it.name()] = i->value();
        } else if (const auto* c = dynamic_cast<const Imf::ChromaticitiesAttribute*>(&a)) {
            const Imf::Chromaticities& v = c->value();
            part.chromaticities = std::vector<float>{v.red.x,  v.red.y,  v.green.x, v.green.y,
                                                     v.blue.x, v.blue.y, v.white.x, v.white.y};
        }
    }
    if (header.hasName()) {
        part.name = header.name();
    }
}

// OpenEXR's messages read `<what it was doing> "PATH". <why>`: the caller names the file
// already, so only the reason is kept.
std::string reason(const std::string& message, const std::string& path) {
    const std::string quoted = "\"" + path + "\". ";
    const std::size_t at = message.find(quoted);
    std::string why = at == std::string::npos ? message : message.substr(at + quoted.size());
    if (!why.empty() && why.back() == '.') {
        why.pop_back();  // the caller's sentence goes on
    }
    return why;
}

bool ends_early(const std::string& message) {
    return message.find("Early end of file") != std::string::npos;
}

// Why the file is no EXR at all (missing, empty, another format), or nothing. EXR files start
// with the magic number 76 2f 31 01.
std::optional<std::string> not_an_exr(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        return std::string("is a directory, not an EXR image");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return "cannot open: " + std::string(std::strerror(errno));
    }
    char magic[4] = {};
    in.read(magic, 4);
    if (in.gcount() == 0) {
        return std::string("is empty, not an EXR image");
    }
    if (in.gcount() < 4 || std::memcmp(magic, "\x76\x2f\x31\x01", 4) != 0) {
        return std::string("is not an EXR image (it does not start with EXR's magic number)");
    }
    return std::nullopt;
}

std::string file_size_text(const std::string& path) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    return ec ? std::string("?") : std::to_string(size);
}

std::string part_text(const ExrPart& part, int index) {
    return "part " + std::to_string(index) + (part.name.empty() ? "" : " ('" + part.name + "')");
}

// After readPixels failed on part `index`: the first block of rows that cannot be read, found
// by reading the data window again in blocks into `buffer` (only on this error path, so a good
// file is read in one call). The file is opened afresh: its stream is spent at the end of file.
// A truncated file names the rows it lacks, a damaged one the first row that fails.
std::string pixel_problem(const std::string& path,
                          const ExrPart& part,
                          int index,
                          const Imf::FrameBuffer& buffer,
                          const std::string& message) {
    constexpr int kBlock = 16;  // rows: a zip chunk, and no more than any tile or chunk size
    int first_bad = part.y0;
    try {
        Imf::MultiPartInputFile again(path.c_str(), Imf::globalThreadCount());
        Imf::InputPart in(again, index);
        in.setFrameBuffer(buffer);
        for (; first_bad < part.y1; first_bad += kBlock) {
            in.readPixels(first_bad, std::min(first_bad + kBlock, part.y1) - 1);
        }
    } catch (const std::exception&) {
        // first_bad is the block that failed
    }
    if (first_bad >= part.y1) {
        // Every block read on its own: no row to blame, only the first read's reason.
        return (ends_early(message) ? "is truncated: " : "is damaged: ") + part_text(part, index)
               + " cannot be read (" + reason(message, path) + ")";
    }
    if (ends_early(message)) {
        return "is truncated: rows " + std::to_string(first_bad) + " to "
               + std::to_string(part.y1 - 1) + " of " + part_text(part, index)
               + " are missing (the file ends at byte " + file_size_text(path) + ")";
    }
    return "is damaged: " + part_text(part, index) + " cannot be read from row "
           + std::to_string(first_bad) + " on (" + reason(message, path) + ")";
}

}  // namespace

std::optional<std::string> read_exr_parts(const std::string& path, std::vector<ExrPart>& parts) {
    parts.clear();
    if (std::optional<std::string> problem = not_an_exr(path)) {
        return problem;
    }
    set_exr_threads(0);
    std::unique_ptr<Imf::MultiPartInputFile> file;
    try {
        file = std::make_unique<Imf::MultiPartInputFile>(path.c_str(), Imf::globalThreadCount());
    } catch (const std::exception& e) {
        if (ends_early(e.what())) {
            return "is truncated: the file ends at byte " + file_size_text(path)
                   + ", inside its header or offset table (before any pixels)";
        }
        return "has a damaged header: " + reason(e.what(), path);
    }
    for (int p = 0; p < file->parts(); ++p) {
        const Imf::Header& header = file->header(p);
        ExrPart& part = parts.emplace_back();
        read_attributes(header, part);
        const Imath::Box2i& display = header.displayWindow();
        const Imath::Box2i& data = header.dataWindow();
        part.full_x0 = display.min.x, part.full_y0 = display.min.y;
        part.full_width = display.max.x - display.min.x + 1;
        part.full_height = display.max.y - display.min.y + 1;
        part.x0 = data.min.x, part.y0 = data.min.y;
        part.x1 = data.max.x + 1, part.y1 = data.max.y + 1;
        part.deep = header.hasType() && Imf::isDeepData(header.type());
        if (part.deep) {
            continue;
        }
        for (auto c = header.channels().begin(); c != header.channels().end(); ++c) {
            // Subsampled channels have fewer pixels than the window; uint channels hold
            // ids, not light: neither is read as colour.
            if (c.channel().xSampling != 1 || c.channel().ySampling != 1
                || c.channel().type == Imf::UINT) {
                part.set_aside.push_back(c.name());
            } else {
                part.channels.push_back(c.name());
            }
        }
        const std::size_t width = std::size_t(part.x1 - part.x0);
        const std::size_t height = std::size_t(part.y1 - part.y0);
        const std::size_t n = part.channels.size();
        if (n == 0) {
            continue;  // only set-aside channels (ids, subsampled chroma): no pixels to read
        }
        // A damaged header may claim any window: refuse what no lpe frame could be before
        // allocating it (2^31 floats, 8 GiB).
        if (double(width) * double(height) * double(std::max<std::size_t>(n, 1))
            > double(std::size_t(1) << 31)) {
            const std::string problem = part_text(part, p) + " claims a data window of "
                                        + std::to_string(width) + "x" + std::to_string(height)
                                        + " with " + std::to_string(n)
                                        + " channels, too large to read";
            parts.clear();
            return problem;
        }
        part.pixels.assign(width * height * n, 0.0f);
        Imf::FrameBuffer buffer;
        for (std::size_t c = 0; c < n; ++c) {
            buffer.insert(part.channels[c],
                          Imf::Slice::Make(Imf::FLOAT, part.pixels.data() + c, data,
                                           n * sizeof(float), width * n * sizeof(float)));
        }
        try {
            Imf::InputPart in(*file, p);
            in.setFrameBuffer(buffer);
            try {
                in.readPixels(data.min.y, data.max.y);
            } catch (const std::exception& e) {
                const std::string problem = pixel_problem(path, part, p, buffer, e.what());
                parts.clear();
                return problem;
            }
        } catch (const std::exception& e) {
            // OpenEXR refuses the frame buffer or the part itself (an unsupported layout).
            parts.clear();
            return "cannot read " + part_text(part, p) + ": " + reason(e.what(), path);
        }
    }
    return std::nullopt;
}

}  // namespace lpe::exr
