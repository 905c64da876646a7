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
#include <exception>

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

}  // namespace

std::optional<std::string> read_exr_parts(const std::string& path, std::vector<ExrPart>& parts) {
    parts.clear();
    set_exr_threads(0);
    try {
        Imf::MultiPartInputFile file(path.c_str(), Imf::globalThreadCount());
        for (int p = 0; p < file.parts(); ++p) {
            const Imf::Header& header = file.header(p);
            ExrPart& part = parts.emplace_back();
            read_attributes(header, part);
            const Imath::Box2i& display = header.displayWindow();
            const Imath::Box2i& data = header.dataWindow();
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
            // A damaged header may claim any window: refuse what no lpe frame could be before
            // allocating it (2^31 floats, 8 GiB).
            if (double(width) * double(height) * double(std::max<std::size_t>(n, 1))
                > double(std::size_t(1) << 31)) {
                parts.clear();
                return "part " + std::to_string(p) + " claims a data window of "
                       + std::to_string(width) + "x" + std::to_string(height) + " with "
                       + std::to_string(n) + " channels, too large to read";
            }
            part.pixels.assign(width * height * n, 0.0f);
            Imf::FrameBuffer buffer;
            for (std::size_t c = 0; c < n; ++c) {
                buffer.insert(part.channels[c],
                              Imf::Slice::Make(Imf::FLOAT, part.pixels.data() + c, data,
                                               n * sizeof(float), width * n * sizeof(float)));
            }
            Imf::InputPart in(file, p);
            in.setFrameBuffer(buffer);
            in.readPixels(data.min.y, data.max.y);
        }
    } catch (const std::exception& e) {
        parts.clear();
        return std::string(e.what());
    }
    return std::nullopt;
}

}  // namespace lpe::exr
