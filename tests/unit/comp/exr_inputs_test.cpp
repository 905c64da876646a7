// EXRs as other renderers write them, written here with OpenEXR's API: moved display windows,
// overscan and crops, parts with data windows of their own, uint channels, tiled and mipmapped
// files, and truncated files.
#include "comp/checks.h"
#include "comp/layers_exr.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <regex>

namespace lpe::comp {
namespace {

namespace fs = std::filesystem;

// Per process, removed at its exit: two builds running their suites on one machine must not
// share files.
std::string scratch(const std::string& name) {
    struct Directory {
        fs::path path =
            fs::temp_directory_path() / ("lpe_exr_inputs_test_" + std::to_string(::getpid()));
        ~Directory() {
            std::error_code ignored;
            fs::remove_all(path, ignored);
        }
    };
    static const Directory dir;
    fs::create_directories(dir.path);
    return (dir.path / name).string();
}

using Box = Imath::Box2i;
// A channel's value at pixel (x, y) of the file's coordinates.
using ValueFn = std::function<float(const std::string& channel, int x, int y)>;

// A value that differs from pixel to pixel and channel to channel, exact in a float.
float ramp(const std::string& channel, int x, int y) {
    return float(channel.size() + channel.back()) + float(x) * 0.5f + float(y) * 64.0f;
}

// One part: a scanline header over `data` in `display`, float channels named `names`.
Imf::Header part_header(const Box& display,
                        const Box& data,
                        const std::vector<std::string>& names,
                        const std::string& part_name = "") {
    Imf::Header header(display, data);
    for (const std::string& name : names) {
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    }
    header.setType(Imf::SCANLINEIMAGE);
    if (!part_name.empty()) {
        header.setName(part_name);
    }
    return header;
}

// Fills a frame buffer over the header's data window with `value` for each float channel;
// `planes` holds the pixels (a plane's buffer stays put when `planes` grows).
Imf::FrameBuffer fill(const Imf::Header& header,
                      const ValueFn& value,
                      std::vector<std::vector<float>>& planes) {
    const Box data = header.dataWindow();
    const int w = data.max.x - data.min.x + 1, h = data.max.y - data.min.y + 1;
    Imf::FrameBuffer buffer;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
        std::vector<float>& plane = planes.emplace_back(std::size_t(w) * h);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                plane[std::size_t(y) * w + x] = value(it.name(), x + data.min.x, y + data.min.y);
            }
        }
        buffer.insert(it.name(), Imf::Slice::Make(Imf::FLOAT, plane.data(), data, sizeof(float),
                                                  sizeof(float) * std::size_t(w)));
    }
    return buffer;
}

void write_parts(const std::string& path,
                 const std::vector<Imf::Header>& headers,
                 const std::vector<ValueFn>& values) {
    Imf::MultiPartOutputFile file(path.c_str(), headers.data(), int(headers.size()));
    for (std::size_t p = 0; p < headers.size(); ++p) {
        std::vector<std::vector<float>> planes;
        Imf::OutputPart part(file, int(p));
        part.setFrameBuffer(fill(headers[p], values[p], planes));
        const Box data = headers[p].dataWindow();
        part.writePixels(data.max.y - data.min.y + 1);
    }
}

// The image read holds exactly the file coordinates of `data`, the window its pixels are in.
void expect_data_window(const LayersImage& image, const Box& data) {
    EXPECT_EQ(image.frame.x0, data.min.x);
    EXPECT_EQ(image.frame.y0, data.min.y);
    ASSERT_EQ(image.beauty.width, data.max.x - data.min.x + 1);
    ASSERT_EQ(image.beauty.height, data.max.y - data.min.y + 1);
}

struct Windows {
    const char* what;
    Box display, data;
};

// The file's display and data windows come through a read and lpe's write exactly, the pixels
// stay at their coordinates, and the preview shows the display window.
void check_windows(const Windows& w) {
    const std::string in = scratch(std::string(w.what) + ".exr");
    write_parts(in, {part_header(w.display, w.data, {"B", "G", "R", "key.B", "key.G", "key.R"})},
                {ramp});
    Expected<LayersImage> image = read_layers_exr(in);
    ASSERT_TRUE(image) << image.errors().front().message;
    const Frame& f = image->frame;
    EXPECT_EQ(f.full_x0, w.display.min.x);
    EXPECT_EQ(f.full_y0, w.display.min.y);
    EXPECT_EQ(f.full_width, w.display.max.x - w.display.min.x + 1);
    EXPECT_EQ(f.full_height, w.display.max.y - w.display.min.y + 1);
    EXPECT_EQ(f.x0, w.data.min.x);
    EXPECT_EQ(f.y0, w.data.min.y);
    ASSERT_EQ(image->beauty.width, w.data.max.x - w.data.min.x + 1);
    EXPECT_EQ(image->beauty.pixel(0, 0)[0], ramp("R", w.data.min.x, w.data.min.y));
    ASSERT_NE(image->find("key"), nullptr);
    EXPECT_EQ(image->find("key")->image.pixel(1, 0)[2],
              ramp("key.B", w.data.min.x + 1, w.data.min.y));

    const std::string out = scratch(std::string(w.what) + "_layers.exr");
    ASSERT_TRUE(write_layers_exr(out, *image, false).empty());
    Imf::InputFile written(out.c_str());
    EXPECT_EQ(written.header().displayWindow(), w.display);
    EXPECT_EQ(written.header().dataWindow(), w.data);

    const RgbImage shown = in_display_window(image->beauty, f);
    ASSERT_EQ(shown.width, f.full_width);
    ASSERT_EQ(shown.height, f.full_height);
    for (int y = 0; y < shown.height; ++y) {
        for (int x = 0; x < shown.width; ++x) {
            const int fx = x + w.display.min.x, fy = y + w.display.min.y;
            const bool has_data = fx >= w.data.min.x && fx <= w.data.max.x && fy >= w.data.min.y
                                  && fy <= w.data.max.y;
            ASSERT_EQ(shown.pixel(x, y)[1], has_data ? ramp("G", fx, fy) : 0.0f)
                << "display pixel (" << x << ", " << y << ")";
        }
    }
}

TEST(ExrWindows, SurviveAReadAndAWriteAndPreviewsShowTheDisplayWindow) {
    for (const Windows& w :
         {Windows{"moved", Box({10, 10}, {109, 59}), Box({10, 10}, {109, 59})},
          Windows{"overscan", Box({0, 0}, {39, 19}), Box({-4, -2}, {43, 21})},
          Windows{"crop", Box({0, 0}, {39, 19}), Box({4, 2}, {23, 11})},
          Windows{"moved_crop", Box({-20, 5}, {19, 24}), Box({-3, 8}, {6, 30})}}) {
        SCOPED_TRACE(w.what);
        check_windows(w);
    }
}

bool inside(const Box& box, int x, int y) {
    return x >= box.min.x && x <= box.max.x && y >= box.min.y && y <= box.max.y;
}

TEST(ExrParts, EachPartIsPlacedInTheUnionOfTheDataWindows) {
    // Arnold's autocrop: each AOV part holds its own bounding box. The beauty's is that of both
    // layers, and the layers sum to it.
    const Box display({0, 0}, {11, 9});
    const Box lighting_box({2, 3}, {5, 6}), gi_box({4, 0}, {11, 4}), beauty_box({2, 0}, {11, 6});
    auto lighting = [&](const std::string&, int x, int y) {
        return inside(lighting_box, x, y) ? 0.25f + float(x) : 0.0f;
    };
    auto gi = [&](const std::string&, int x, int y) {
        return inside(gi_box, x, y) ? 0.5f + float(y) : 0.0f;
    };
    auto beauty = [&](const std::string& c, int x, int y) {
        return lighting(c, x, y) + gi(c, x, y);
    };
    const std::string path = scratch("autocrop.exr");
    write_parts(path,
                {part_header(display, beauty_box, {"B", "G", "R"}, "rgba"),
                 part_header(display, lighting_box, {"B", "G", "R"}, "lighting"),
                 part_header(display, gi_box, {"B", "G", "R"}, "gi")},
                {beauty, lighting, gi});
    Expected<LayersImage> image = read_layers_exr(path);
    ASSERT_TRUE(image) << image.errors().front().message;
    ASSERT_NO_FATAL_FAILURE(expect_data_window(*image, beauty_box));
    const ExrLayer* l = image->find("lighting");
    const ExrLayer* g = image->find("gi");
    ASSERT_TRUE(l && g);
    for (int y = 0; y < 7; ++y) {
        for (int x = 0; x < 10; ++x) {
            ASSERT_EQ(l->image.pixel(x, y)[0], lighting("R", x + 2, y)) << x << ", " << y;
            ASSERT_EQ(g->image.pixel(x, y)[0], gi("R", x + 2, y)) << x << ", " << y;
        }
    }
    const SumCheck sum = check_sum({&l->image, &g->image}, image->beauty);
    EXPECT_EQ(sum.max_absolute_error, 0.0);

    // A layer whose window sticks out of the beauty's: the union holds it, the beauty is zero
    // there, and lpe's write keeps the union.
    const std::string wider = scratch("autocrop_wider.exr");
    const Box small_beauty({2, 2}, {11, 9}), corner({0, 0}, {3, 3});
    write_parts(wider,
                {part_header(display, small_beauty, {"B", "G", "R"}, "rgba"),
                 part_header(display, corner, {"B", "G", "R"}, "spill")},
                {ramp, ramp});
    Expected<LayersImage> union_image = read_layers_exr(wider);
    ASSERT_TRUE(union_image) << union_image.errors().front().message;
    EXPECT_EQ(union_image->frame.x0, 0);
    EXPECT_EQ(union_image->beauty.width, 12);
    EXPECT_EQ(union_image->beauty.pixel(0, 0)[0], 0.0f);
    EXPECT_EQ(union_image->beauty.pixel(2, 2)[0], ramp("R", 2, 2));
    EXPECT_EQ(union_image->find("spill")->image.pixel(0, 0)[0], ramp("R", 0, 0));
    EXPECT_EQ(union_image->find("spill")->image.pixel(4, 4)[0], 0.0f);
    const std::string out = scratch("autocrop_layers.exr");
    ASSERT_TRUE(write_layers_exr(out, *union_image, false).empty());
    Imf::InputFile written(out.c_str());
    EXPECT_EQ(written.header().dataWindow(), Box({0, 0}, {11, 9}));
}

TEST(ExrChannels, UintChannelsAreSetAsideAndReported) {
    // Id channels (uint, as Arnold's and V-Ray's id AOVs are) are not light, even when they are
    // named like a colour layer: the beauty and the layers read, the ids are listed among the
    // skipped channels and are no layer.
    const std::string path = scratch("ids.exr");
    const Box window({0, 0}, {5, 3});
    const std::vector<std::string> ids{"id", "object.B", "object.G", "object.R"};
    Imf::Header header =
        part_header(window, window, {"B", "G", "R", "diffuse.B", "diffuse.G", "diffuse.R"});
    const Imf::Header floats = header;
    for (const std::string& name : ids) {
        header.channels().insert(name, Imf::Channel(Imf::UINT));
    }
    {
        std::vector<std::vector<float>> planes;
        Imf::FrameBuffer buffer = fill(floats, ramp, planes);
        std::vector<unsigned int> values(24, 7u);
        for (const std::string& name : ids) {
            buffer.insert(name, Imf::Slice(Imf::UINT, reinterpret_cast<char*>(values.data()),
                                           sizeof(unsigned int), 6 * sizeof(unsigned int)));
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(buffer);
        file.writePixels(4);
    }
    Expected<LayersImage> image = read_layers_exr(path);
    ASSERT_TRUE(image) << image.errors().front().message;
    EXPECT_EQ(image->skipped, ids);
    ASSERT_EQ(image->layers.size(), 1u);
    EXPECT_EQ(image->layers[0].name, "diffuse");
    EXPECT_EQ(image->beauty.pixel(5, 3)[0], ramp("R", 5, 3));
    EXPECT_EQ(image->layers[0].image.pixel(5, 3)[2], ramp("diffuse.B", 5, 3));
}

TEST(ExrParts, APartOfIdsOnlyIsSkippedAndWidensNothing) {
    // An id AOV in a part of its own (uint channels only, its own small window): the file reads,
    // the ids are listed as skipped, and the data window is the colour parts' alone.
    const std::string path = scratch("id_part.exr");
    const Box display({0, 0}, {7, 5}), colour({1, 1}, {6, 4}), ids({5, 3}, {7, 5});
    Imf::Header beauty = part_header(display, colour, {"B", "G", "R"}, "rgba");
    Imf::Header id_part(display, ids);
    id_part.channels().insert("id", Imf::Channel(Imf::UINT));
    id_part.setType(Imf::SCANLINEIMAGE);
    id_part.setName("ids");
    {
        const Imf::Header headers[] = {beauty, id_part};
        Imf::MultiPartOutputFile file(path.c_str(), headers, 2);
        std::vector<std::vector<float>> planes;
        Imf::OutputPart colour_part(file, 0);
        colour_part.setFrameBuffer(fill(beauty, ramp, planes));
        colour_part.writePixels(4);
        std::vector<unsigned int> values(9, 3u);
        Imf::FrameBuffer buffer;
        buffer.insert("id", Imf::Slice::Make(Imf::UINT, values.data(), ids, sizeof(unsigned int),
                                             3 * sizeof(unsigned int)));
        Imf::OutputPart id_out(file, 1);
        id_out.setFrameBuffer(buffer);
        id_out.writePixels(3);
    }
    Expected<LayersImage> image = read_layers_exr(path);
    ASSERT_TRUE(image) << image.errors().front().message;
    EXPECT_EQ(image->skipped, std::vector<std::string>{"id"});
    ASSERT_NO_FATAL_FAILURE(expect_data_window(*image, colour));
    EXPECT_EQ(image->beauty.pixel(0, 0)[0], ramp("R", 1, 1));
}

TEST(ExrWindows, AHugeDisplayWindowIsRefusedBeforeAnythingIsAllocated) {
    // Four pixels of data in a display window no preview could hold: refused on reading, with
    // the file named, not an allocation failure after the EXRs are written.
    const std::string path = scratch("huge_display.exr");
    write_parts(path,
                {part_header(Box({0, 0}, {199999, 199999}), Box({0, 0}, {1, 1}), {"B", "G", "R"})},
                {ramp});
    Expected<LayersImage> image = read_layers_exr(path);
    ASSERT_FALSE(image);
    EXPECT_EQ(image.errors().front().message,
              path + ": claims a display window of 200000x200000 pixels, too large to show");
}

// A tiled file, one level or mipmapped: the level-0 pixels are read, the smaller levels
// (filled with another value here) are not.
const Box kTiledWindow({3, 2}, {22, 13});  // 20x12: neither a multiple of the 8x8 tiles

void write_tiled(const std::string& path, Imf::LevelMode mode) {
    const Box& window = kTiledWindow;
    Imf::Header header(window, window);
    for (const char* name : {"B", "G", "R", "spec.B", "spec.G", "spec.R"}) {
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    }
    header.setTileDescription(Imf::TileDescription(8, 8, mode, Imf::ROUND_DOWN));
    Imf::TiledOutputFile file(path.c_str(), header);
    for (int level = 0; level < file.numLevels(); ++level) {
        const Box box = file.dataWindowForLevel(level);
        Imf::Header level_header(box, box);
        level_header.channels() = header.channels();
        std::vector<std::vector<float>> planes;
        const ValueFn value = level == 0
                                  ? ValueFn(ramp)
                                  : ValueFn([](const std::string&, int, int) { return 99.0f; });
        file.setFrameBuffer(fill(level_header, value, planes));
        file.writeTiles(0, file.numXTiles(level) - 1, 0, file.numYTiles(level) - 1, level);
    }
}

TEST(ExrTiles, TiledAndMipmappedFilesReadTheirFullResolution) {
    for (const Imf::LevelMode mode : {Imf::ONE_LEVEL, Imf::MIPMAP_LEVELS}) {
        const std::string path = scratch(mode == Imf::ONE_LEVEL ? "tiled.exr" : "mipmapped.exr");
        write_tiled(path, mode);
        Expected<LayersImage> image = read_layers_exr(path);
        ASSERT_TRUE(image) << image.errors().front().message;
        ASSERT_NO_FATAL_FAILURE(expect_data_window(*image, kTiledWindow));
        const ExrLayer* spec = image->find("spec");
        ASSERT_NE(spec, nullptr);
        for (int y = 0; y < 12; ++y) {
            for (int x = 0; x < 20; ++x) {
                ASSERT_EQ(image->beauty.pixel(x, y)[1], ramp("G", x + 3, y + 2)) << x << ", " << y;
                ASSERT_EQ(spec->image.pixel(x, y)[0], ramp("spec.R", x + 3, y + 2));
            }
        }
    }
}

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::size_t count(const std::string& text, const std::string& part) {
    std::size_t n = 0;
    for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
        ++n;
    }
    return n;
}

TEST(ExrDamage, TruncatedOrDamagedFilesSayWhatAndWhereInOneLine) {
    // 64 rows of noise in zip blocks of 16 rows, then cut: the message names the file once, says
    // it is truncated and which rows are missing, in lpe's words rather than OpenEXR's.
    LayersImage image;
    image.frame = {8, 64, 0, 0};
    image.beauty = RgbImage(8, 64);
    std::uint32_t state = 12345;
    for (float& v : image.beauty.rgb) {
        state = state * 1664525u + 1013904223u;
        v = float(state >> 8) / float(1 << 24);
    }
    const std::string whole = scratch("whole.exr");
    ASSERT_TRUE(write_layers_exr(whole, image, false).empty());
    const std::string bytes = file_bytes(whole);

    const std::string cut = scratch("cut.exr");
    const std::size_t kept = bytes.size() * 5 / 8;
    { std::ofstream(cut, std::ios::binary) << bytes.substr(0, kept); }
    Expected<LayersImage> a = read_layers_exr(cut);
    ASSERT_FALSE(a);
    const std::string message = a.errors().front().message;
    EXPECT_TRUE(std::regex_match(
        message, std::regex(std::regex_replace(cut, std::regex("[.]"), "[.]")
                            + ": is truncated: rows (16|32|48) to 63 of part 0 are missing \\(the "
                              "file ends at byte "
                            + std::to_string(kept) + "\\)")))
        << message;
    EXPECT_EQ(count(message, cut), 1u) << message;

    const std::string header_only = scratch("header_only.exr");
    { std::ofstream(header_only, std::ios::binary) << bytes.substr(0, 60); }
    Expected<LayersImage> b = read_layers_exr(header_only);
    ASSERT_FALSE(b);
    EXPECT_EQ(b.errors().front().message,
              header_only
                  + ": is truncated: the file ends at byte 60, inside its header or offset table "
                    "(before any pixels)");

    // A smooth image compresses, so zlib notices the damage: the first row that fails is named.
    LayersImage smooth;
    smooth.frame = {8, 64, 0, 0};
    smooth.beauty = RgbImage(8, 64);
    for (std::size_t i = 0; i < smooth.beauty.rgb.size(); ++i) {
        smooth.beauty.rgb[i] = float(i / 24) / 64.0f;
    }
    ASSERT_TRUE(write_layers_exr(whole, smooth, false).empty());
    std::string damaged_bytes = file_bytes(whole);
    for (std::size_t i = damaged_bytes.size() * 3 / 4, n = 0; n < 8; ++i, ++n) {
        damaged_bytes[i] = char(damaged_bytes[i] ^ 0x5a);
    }
    const std::string damaged = scratch("damaged.exr");
    { std::ofstream(damaged, std::ios::binary) << damaged_bytes; }
    Expected<LayersImage> d = read_layers_exr(damaged);
    ASSERT_FALSE(d);
    EXPECT_TRUE(std::regex_match(
        d.errors().front().message,
        std::regex(
            ".*damaged[.]exr: is damaged: part 0 cannot be read from row (16|32|48) on \\(.+\\)")))
        << d.errors().front().message;

    const std::string png = scratch("not_an_exr.exr");
    { std::ofstream(png, std::ios::binary) << "\x89PNG\r\n\x1a\n"; }
    Expected<LayersImage> c = read_layers_exr(png);
    ASSERT_FALSE(c);
    EXPECT_EQ(c.errors().front().message,
              png + ": is not an EXR image (it does not start with EXR's magic number)");

    const std::string directory = scratch("a_directory.exr");
    fs::create_directories(directory);
    Expected<LayersImage> e = read_layers_exr(directory);
    ASSERT_FALSE(e);
    EXPECT_EQ(e.errors().front().message, directory + ": is a directory, not an EXR image");
}

}  // namespace
}  // namespace lpe::comp
