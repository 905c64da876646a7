// Layers EXRs: what lpe writes reads back bit for bit, and EXRs written the way other renderers
// write them (bare layer names, r/g/b spellings, lone channels, several parts) read as expected.
#include "comp/layers_exr.h"

#include "comp/checks.h"
#include "comp/recombine.h"
#include "lpe/parser.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDeepFrameBuffer.h>
#include <OpenEXR/ImfDeepScanLineOutputFile.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

namespace lpe::comp {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / "lpe_layers_exr_test";
    fs::create_directories(dir);
    return (dir / name).string();
}

RgbImage ramp(int w, int h, float scale) {
    RgbImage image(w, h);
    for (std::size_t i = 0; i < image.rgb.size(); ++i) {
        image.rgb[i] = scale * float(i % 17) / 7.0f;
    }
    return image;
}

TEST(LayersExr, RoundTripIsExact) {
    LayersImage image;
    image.frame = {20, 10, 4, 2};
    image.beauty = ramp(8, 5, 1.0f);
    image.alpha.assign(40, 1.0f);
    image.layers = {{"lighting", "C<RD>L", ramp(8, 5, 0.5f)}, {"gi", "", ramp(8, 5, 0.25f)}};
    image.colour_space = "Linear Rec.709 (sRGB)";
    image.samples = 64;
    const std::string path = scratch("round_trip.exr");
    ASSERT_TRUE(write_layers_exr(path, image, false).empty());
    Expected<LayersImage> back = read_layers_exr(path);
    ASSERT_TRUE(back) << back.errors().front().message;
    EXPECT_EQ(back->frame.full_width, 20);
    EXPECT_EQ(back->frame.x0, 4);
    EXPECT_EQ(back->frame.y0, 2);
    EXPECT_EQ(back->beauty.rgb, image.beauty.rgb);
    EXPECT_EQ(back->alpha, image.alpha);
    ASSERT_EQ(back->layers.size(), 2u);
    EXPECT_EQ(back->layers[0].name, "lighting");  // file order, not EXR's alphabetical order
    EXPECT_EQ(back->layers[0].expression, "C<RD>L");
    EXPECT_EQ(back->layers[0].image.rgb, image.layers[0].image.rgb);
    EXPECT_EQ(back->layers[1].image.rgb, image.layers[1].image.rgb);
    EXPECT_EQ(back->colour_space, "Linear Rec.709 (sRGB)");
    EXPECT_EQ(back->samples, 64);
}

// Writes channels with OpenImageIO directly, as another renderer would.
void write_raw(const std::string& path,
               const std::vector<std::string>& names,
               int w,
               int h,
               const std::vector<float>& values_per_channel) {
    OIIO::ImageSpec spec(w, h, int(names.size()), OIIO::TypeDesc::HALF);
    spec.channelnames = names;
    std::vector<float> pixels(std::size_t(w) * h * names.size());
    for (std::size_t p = 0; p < std::size_t(w) * h; ++p) {
        for (std::size_t c = 0; c < names.size(); ++c) {
            pixels[p * names.size() + c] = values_per_channel[c];
        }
    }
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out && out->open(path, spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
    ASSERT_TRUE(out->close());
}

TEST(LayersExr, ReadsForeignNamingAndSetsLoneChannelsAside) {
    const std::string path = scratch("foreign.exr");
    write_raw(path,
              {"R", "G", "B", "A", "VRayLighting.R", "VRayLighting.G", "VRayLighting.B",
               "diffuse.red", "diffuse.green", "diffuse.blue", "depth.Z", "mask.R"},
              4, 3,
              {0.75f, 0.5f, 0.25f, 1.0f, 0.5f, 0.25f, 0.125f, 0.25f, 0.25f, 0.125f, 9.0f, 1.0f});
    Expected<LayersImage> image = read_layers_exr(path);
    ASSERT_TRUE(image) << image.errors().front().message;
    ASSERT_EQ(image->layers.size(), 2u);
    ASSERT_NE(image->find("VRayLighting"), nullptr);
    ASSERT_NE(image->find("diffuse"), nullptr);
    EXPECT_FLOAT_EQ(image->find("diffuse")->image.rgb[2], 0.125f);
    EXPECT_EQ(image->skipped, (std::vector<std::string>{"depth.Z", "mask.R"}));
    // The two layers sum to the beauty exactly here (representable halves).
    const SumCheck sum = check_sum(
        {&image->find("VRayLighting")->image, &image->find("diffuse")->image}, image->beauty);
    EXPECT_EQ(sum.max_absolute_error, 0.0);
}

// A header of `w` x `h` float channels, as another renderer's writer would make it.
Imf::Header foreign_header(int w, int h, const std::vector<std::string>& names) {
    Imf::Header header(w, h);
    for (const std::string& name : names) {
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    }
    header.setType(Imf::SCANLINEIMAGE);  // the multi-part writer wants every part's type
    return header;
}

// Writes parts of constant channels: each part's names and one value per channel.
void write_parts(const std::string& path,
                 const std::vector<Imf::Header>& headers,
                 const std::vector<std::vector<float>>& values) {
    Imf::MultiPartOutputFile file(path.c_str(), headers.data(), int(headers.size()));
    for (std::size_t p = 0; p < headers.size(); ++p) {
        const Imath::Box2i window = headers[p].dataWindow();
        const int w = window.max.x + 1, h = window.max.y + 1;
        std::vector<std::vector<float>> planes;
        Imf::FrameBuffer buffer;
        std::size_t c = 0;
        for (auto it = headers[p].channels().begin(); it != headers[p].channels().end();
             ++it, ++c) {
            planes.emplace_back(std::size_t(w) * h, values[p][c]);
            buffer.insert(it.name(),
                          Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes.back().data()),
                                     sizeof(float), sizeof(float) * w));
        }
        Imf::OutputPart part(file, int(p));
        part.setFrameBuffer(buffer);
        part.writePixels(h);
    }
}

TEST(LayersExr, ReadsNamedPartsWithBareChannels) {
    // Several renderers write one part per AOV, named after it, with channels R G B.
    Imf::Header beauty = foreign_header(3, 2, {"B", "G", "R"});
    beauty.setName("rgba");
    Imf::Header lighting = foreign_header(3, 2, {"B", "G", "R"});
    lighting.setName("VRayLighting");
    const std::string path = scratch("parts.exr");
    write_parts(path, {beauty, lighting}, {{0.25f, 0.5f, 1.0f}, {0.125f, 0.25f, 0.5f}});
    Expected<LayersImage> image = read_layers_exr(path);
    ASSERT_TRUE(image) << image.errors().front().message;
    ASSERT_EQ(image->layers.size(), 1u);
    EXPECT_EQ(image->layers[0].name, "VRayLighting");
    EXPECT_EQ(image->beauty.rgb[0], 1.0f);  // R, though B comes first in the file
    EXPECT_EQ(image->layers[0].image.rgb[2], 0.125f);
    EXPECT_EQ(image->colour_space, "Linear");  // no chromaticities: EXR's default, Rec.709
}

TEST(LayersExr, NamesAcesPrimariesAndRefusesDeepFiles) {
    Imf::Header acescg = foreign_header(2, 2, {"B", "G", "R"});
    Imf::addChromaticities(acescg, Imf::Chromaticities({0.713f, 0.293f}, {0.165f, 0.830f},
                                                       {0.128f, 0.044f}, {0.32168f, 0.33767f}));
    const std::string path = scratch("acescg.exr");
    write_parts(path, {acescg}, {{0.0f, 0.0f, 0.0f}});
    Expected<LayersImage> image = read_layers_exr(path);
    ASSERT_TRUE(image) << image.errors().front().message;
    EXPECT_EQ(image->colour_space, "ACEScg");

    Imf::Header deep = foreign_header(2, 2, {"A", "B", "G", "R"});
    deep.setType(Imf::DEEPSCANLINE);
    deep.compression() = Imf::ZIPS_COMPRESSION;
    const std::string deep_path = scratch("deep.exr");
    {
        Imf::DeepScanLineOutputFile file(deep_path.c_str(), deep);
        // One sample a pixel, every channel 0.5: OpenEXR wants a slice for each channel.
        std::vector<unsigned int> counts(4, 1);
        std::vector<float> values(4, 0.5f);
        std::vector<const float*> pointers(4);
        for (std::size_t p = 0; p < 4; ++p) {
            pointers[p] = &values[p];
        }
        Imf::DeepFrameBuffer buffer;
        buffer.insertSampleCountSlice(Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data()),
                                                 sizeof(unsigned), 2 * sizeof(unsigned)));
        for (const char* name : {"A", "B", "G", "R"}) {
            buffer.insert(name, Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(pointers.data()),
                                               sizeof(float*), 2 * sizeof(float*), sizeof(float)));
        }
        file.setFrameBuffer(buffer);
        file.writePixels(2);
    }
    Expected<LayersImage> refused = read_layers_exr(deep_path);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.errors().front().message.find("is a deep image"), std::string::npos);
}

TEST(LayersExr, RefusesFilesWithoutABeautyOrThatAreNotImages) {
    const std::string no_beauty = scratch("no_beauty.exr");
    write_raw(no_beauty, {"diffuse.R", "diffuse.G", "diffuse.B"}, 2, 2, {1, 1, 1});
    Expected<LayersImage> a = read_layers_exr(no_beauty);
    ASSERT_FALSE(a);
    EXPECT_NE(a.errors().front().message.find("has no beauty"), std::string::npos);

    const std::string text = scratch("not_an_image.exr");
    { std::ofstream(text) << "not an image"; }
    Expected<LayersImage> b = read_layers_exr(text);
    ASSERT_FALSE(b);
    EXPECT_NE(b.errors().front().message.find(text), std::string::npos);
}

TEST(LayersExr, AFailedWriteLeavesTheEarlierFile) {
    const std::string path = scratch("kept.exr");
    LayersImage image;
    image.frame = {2, 2, 0, 0};
    image.beauty = ramp(2, 2, 1.0f);
    ASSERT_TRUE(write_layers_exr(path, image, false).empty());
    const auto size = fs::file_size(path);
    image.layers = {{"wrong_size", "", ramp(3, 2, 1.0f)}};
    EXPECT_FALSE(write_layers_exr(path, image, false).empty());
    EXPECT_EQ(fs::file_size(path), size);
    EXPECT_FALSE(write_layers_exr(scratch("no_such_dir/x.exr"),
                                  LayersImage{{2, 2, 0, 0}, ramp(2, 2, 1), {}, {}, {}, 0, {}, {}},
                                  false)
                     .empty());
}

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(LayersExr, SameLayersSameBytes) {
    // Deterministic output: no capture date, so the same layers written a second apart are the
    // same file (OpenImageIO stamped every file with the time it was written).
    LayersImage image;
    image.frame = {8, 5, 0, 0};
    image.beauty = ramp(8, 5, 1.0f);
    image.layers = {{"lighting", "C<RD>L", ramp(8, 5, 0.5f)}};
    const std::string a = scratch("same_a.exr"), b = scratch("same_b.exr");
    ASSERT_TRUE(write_layers_exr(a, image, false).empty());
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    ASSERT_TRUE(write_layers_exr(b, image, false).empty());
    EXPECT_EQ(file_bytes(a), file_bytes(b));
    auto in = OIIO::ImageInput::open(a);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().find_attribute("DateTime"), nullptr);
}

TEST(LayersExr, HalfLayersClampToTheLargestHalfAndReportProgress) {
    // A lamp seen directly is brighter than a half can hold; infinity would turn into NaN in the
    // first grade, so the file keeps the largest finite half instead.
    LayersImage image;
    image.frame = {4, 40, 0, 0};
    image.beauty = ramp(4, 40, 1.0f);
    image.beauty.rgb[0] = 1e6f;
    image.beauty.rgb[1] = -1e6f;
    std::uint64_t largest = 0, total_heard = 0;
    const ProgressFn watcher = [&](std::uint64_t done, std::uint64_t total) {
        EXPECT_LE(done, total);
        largest = std::max(largest, done);
        total_heard = total;
    };
    const std::string path = scratch("half.exr");
    ASSERT_TRUE(write_layers_exr(path, image, true, watcher).empty());
    EXPECT_EQ(largest, 40u);  // rows
    EXPECT_EQ(total_heard, 40u);
    Expected<LayersImage> back = read_layers_exr(path);
    ASSERT_TRUE(back) << back.errors().front().message;
    EXPECT_EQ(back->beauty.rgb[0], 65504.0f);
    EXPECT_EQ(back->beauty.rgb[1], -65504.0f);
    EXPECT_EQ(back->beauty.rgb[17], 0.0f);
    EXPECT_NEAR(back->beauty.rgb[5], image.beauty.rgb[5], 1e-3f);  // half's rounding, no more
}

TEST(SumCheck, FindsTheWorstPixelAndTheErrorImage) {
    RgbImage a(3, 2), b(3, 2), target(3, 2);
    for (std::size_t i = 0; i < target.rgb.size(); ++i) {
        a.rgb[i] = 0.25f, b.rgb[i] = 0.5f, target.rgb[i] = 0.75f;
    }
    target.rgb[3 * 4 + 1] = 0.70f;  // pixel (1, 1), green
    const SumCheck sum = check_sum({&a, &b}, target);
    EXPECT_NEAR(sum.max_absolute_error, 0.05, 1e-6);
    EXPECT_NEAR(sum.max_relative_error, 0.05 / 0.70, 1e-6);
    EXPECT_EQ(sum.worst_x, 1);
    EXPECT_EQ(sum.worst_y, 1);
    EXPECT_NEAR(sum.error.rgb[3 * 4 + 1], 0.05, 1e-6);
    EXPECT_EQ(sum.error.rgb[0], 0.0f);
    EXPECT_FALSE(sum.within(1e-3));
}

TEST(Recombine, RemainderIsTheUniverseMinusTheLayers) {
    Expected<Expression> universe = parse_expression("C.*");
    Expected<Expression> lighting = parse_expression("C<RD>L");
    Expected<Expression> no_coat = parse_expression("(C.*)-(C.'mcoat'.*)");
    ASSERT_TRUE(universe && lighting && no_coat);
    Expected<Expression> r = remainder_expression(*universe, {&*lighting, &*no_coat});
    ASSERT_TRUE(r) << r.errors().front().message;
    EXPECT_EQ(r->source, "(C.*)-((C<RD>L)|((C.*)-(C.'mcoat'.*)))");
    // Each layer's remainder completes it to a partition of the universe.
    for (const Expression* layer : {&*lighting, &*no_coat}) {
        Expected<Expression> rest = remainder_expression(*universe, {layer});
        ASSERT_TRUE(rest);
        std::vector<NamedExpression> parts{{"layer", *layer}, {"remainder", *rest}};
        Expected<PartitionReport> report = check_partition(parts, *universe);
        ASSERT_TRUE(report);
        EXPECT_TRUE(report->partitions()) << rest->source;
    }
}

TEST(Recombine, SumsInOrder) {
    RgbImage a = ramp(4, 4, 1.0f), b = ramp(4, 4, 2.0f);
    const RgbImage sum = recombine({&a, &b}, 4, 4);
    for (std::size_t i = 0; i < sum.rgb.size(); ++i) {
        EXPECT_EQ(sum.rgb[i], a.rgb[i] + b.rgb[i]);
    }
}

}  // namespace
}  // namespace lpe::comp
