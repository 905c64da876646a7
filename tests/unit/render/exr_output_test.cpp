// Unit tests of the EXR writer, read back with OpenImageIO as the compositor and other readers
// would: channel names, data window inside the full frame, pixel type, header attributes, the
// means it stores, the half clamp, the unrendered pixels of a partial frame, and that the same
// frame always gives the same bytes.
#include "render/exr_output.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

namespace lpe::render {
namespace {

// A 4x3 frame with the window (1,1)-(3,3) rendered at 2 samples: every sum is 2 * its mean, and
// the beauty's mean at pixel p is p / 8, so each value is exact in float and in half.
RenderedFrame small_frame() {
    RenderedFrame f;
    f.width = 4;
    f.height = 3;
    f.window = {1, 1, 3, 3};
    f.samples = 2;
    const std::size_t n = 12;
    f.beauty.assign(n, Rgb(0.0f));
    f.beauty_squares.assign(n, Rgb(0.0f));
    f.alpha.assign(n, 2.0f);
    f.done.assign(n, 0);
    f.aov_names = {"dd"};
    f.aov_expressions = {"C<RD>L"};
    f.aovs.assign(1, std::vector<Rgb>(n, Rgb(0.0f)));
    f.aov_squares.assign(1, std::vector<Rgb>(n, Rgb(0.0f)));
    f.depth.assign(n, 0.0f);
    f.normal.assign(n, Vec3{0, 0, 0});
    f.albedo.assign(n, Rgb(0.0f));
    for (std::size_t p = 0; p < n; ++p) {
        const float mean = float(p) / 8.0f;
        f.beauty[p] = Rgb(2 * mean, 2 * mean + 1, 2 * mean + 2);
        f.aovs[0][p] = Rgb(2 * mean, 0, 0);
        f.depth[p] = 2 * (float(p) + 10);  // both samples hit, at depth p + 10
        f.normal[p] = Vec3{0, 3, 0};
        f.done[p] = 1;
    }
    return f;
}

struct ReadBack {
    OIIO::ImageSpec spec;
    std::vector<float> pixels;  ///< the data window, every channel, interleaved

    float at(int x, int y, const std::string& channel) const {
        const int c = spec.channelindex(channel);
        EXPECT_GE(c, 0) << channel;
        const std::size_t i = std::size_t((y - spec.y) * spec.width + (x - spec.x));
        return pixels[i * std::size_t(spec.nchannels) + std::size_t(std::max(c, 0))];
    }
};

class ExrOutputTest : public ::testing::Test {
protected:
    std::filesystem::path path_ = std::filesystem::temp_directory_path()
                                  / ("lpe_exr_output_test_" + std::to_string(getpid()) + ".exr");

    void TearDown() override { std::filesystem::remove(path_); }

    ReadBack write_and_read(const RenderedFrame& frame, const ExrOptions& options) {
        const std::vector<Diagnostic> errors = write_exr(frame, path_.string(), options);
        EXPECT_TRUE(errors.empty()) << errors.front().message;
        ReadBack r;
        auto in = OIIO::ImageInput::open(path_.string());
        EXPECT_TRUE(in) << OIIO::geterror();
        if (!in) {
            return r;
        }
        r.spec = in->spec();
        r.pixels.resize(std::size_t(r.spec.width) * std::size_t(r.spec.height)
                        * std::size_t(r.spec.nchannels));
        EXPECT_TRUE(
            in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::FLOAT, r.pixels.data()));
        return r;
    }
};

TEST_F(ExrOutputTest, StoresTheWindowInsideTheFullFrame) {
    const ReadBack r = write_and_read(small_frame(), {});
    EXPECT_EQ(r.spec.x, 1);
    EXPECT_EQ(r.spec.y, 1);
    EXPECT_EQ(r.spec.width, 2);
    EXPECT_EQ(r.spec.height, 2);
    EXPECT_EQ(r.spec.full_x, 0);
    EXPECT_EQ(r.spec.full_y, 0);
    EXPECT_EQ(r.spec.full_width, 4);
    EXPECT_EQ(r.spec.full_height, 3);
}

TEST_F(ExrOutputTest, HasTheBeautyEachAovAndTheDataLayers) {
    ExrOptions options;
    options.variance = true;
    options.data = true;
    const ReadBack r = write_and_read(small_frame(), options);
    std::vector<std::string> names = r.spec.channelnames;
    std::sort(names.begin(), names.end());
    const std::vector<std::string> expected = {
        "A",    "B",        "G",          "N.X",        "N.Y",       "N.Z",
        "R",    "albedo.B", "albedo.G",   "albedo.R",   "dd.B",      "dd.G",
        "dd.R", "depth.Z",  "variance.B", "variance.G", "variance.R"};
    EXPECT_EQ(names, expected);
    EXPECT_EQ(r.spec.alpha_channel, r.spec.channelindex("A"));
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::FLOAT);
    // Pixel (2, 1) is pixel 6 of the frame: the means are the sums over 2 samples.
    EXPECT_EQ(r.at(2, 1, "R"), 6.0f / 8);
    EXPECT_EQ(r.at(2, 1, "G"), 6.0f / 8 + 0.5f);
    EXPECT_EQ(r.at(2, 1, "B"), 6.0f / 8 + 1);
    EXPECT_EQ(r.at(2, 1, "A"), 1.0f);
    EXPECT_EQ(r.at(2, 1, "dd.R"), 6.0f / 8);
    EXPECT_EQ(r.at(2, 1, "depth.Z"), 6.0f + 10);  // averaged over the 2 samples that hit
    EXPECT_EQ(r.at(2, 1, "N.Y"), 1.0f);
}

TEST_F(ExrOutputTest, CarriesTheSettingsAndExpressionsInTheHeader) {
    ExrOptions options;
    options.attributes = {{"lpe:integrator", "mis"}, {"Software", "lpe-render test"}};
    const ReadBack r = write_and_read(small_frame(), options);
    EXPECT_EQ(r.spec.get_string_attribute("compression"), "zip");
    EXPECT_EQ(r.spec.get_int_attribute("lpe:samples"), 2);
    EXPECT_EQ(r.spec.get_int_attribute("lpe:partial", -1), 0);
    EXPECT_EQ(r.spec.get_int_attribute("lpe:invalid_contributions", -1), 0);
    EXPECT_EQ(r.spec.get_string_attribute("lpe:aov:dd"), "C<RD>L");
    EXPECT_EQ(r.spec.get_string_attribute("lpe:integrator"), "mis");
    EXPECT_EQ(r.spec.get_string_attribute("Software"), "lpe-render test");
    // No capture date: it would make every file different (see SameFrameSameBytes).
    EXPECT_EQ(r.spec.find_attribute("DateTime"), nullptr);
    const OIIO::ParamValue* chromaticities = r.spec.find_attribute("chromaticities");
    ASSERT_NE(chromaticities, nullptr);
    ASSERT_EQ(chromaticities->type(), OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8));
    const float* c = static_cast<const float*>(chromaticities->data());
    const std::vector<float> rec709 = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    EXPECT_EQ(std::vector<float>(c, c + 8), rec709);
}

TEST_F(ExrOutputTest, SameFrameSameBytes) {
    // Deterministic output: written twice, a second apart, the files are identical.
    auto bytes = [&] {
        EXPECT_TRUE(write_exr(small_frame(), path_.string(), {}).empty());
        std::ifstream in(path_, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string first = bytes();
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    EXPECT_FALSE(first.empty());
    EXPECT_EQ(bytes(), first);
}

TEST_F(ExrOutputTest, HalfChannelsClampToTheLargestHalf) {
    RenderedFrame frame = small_frame();
    frame.beauty[5] = Rgb(2e6f, -2e6f, 2.0f);
    ExrOptions options;
    options.half = true;
    const ReadBack r = write_and_read(frame, options);
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::HALF);
    EXPECT_EQ(r.at(1, 1, "R"), 65504.0f);
    EXPECT_EQ(r.at(1, 1, "G"), -65504.0f);
    EXPECT_EQ(r.at(1, 1, "B"), 1.0f);
    EXPECT_EQ(r.at(2, 1, "R"), 6.0f / 8);
}

TEST_F(ExrOutputTest, UnrenderedPixelsOfAPartialFrameAreZero) {
    RenderedFrame frame = small_frame();
    frame.partial = true;
    frame.done[6] = 0;
    const ReadBack r = write_and_read(frame, {});
    EXPECT_EQ(r.spec.get_int_attribute("lpe:partial"), 1);
    EXPECT_EQ(r.at(2, 1, "R"), 0.0f);
    EXPECT_EQ(r.at(2, 1, "A"), 0.0f);
    EXPECT_EQ(r.at(1, 1, "R"), 5.0f / 8);
}

TEST_F(ExrOutputTest, AFailedWriteLeavesNoFile) {
    const std::filesystem::path missing = path_.parent_path() / "lpe_no_such_dir" / "out.exr";
    const std::vector<Diagnostic> errors = write_exr(small_frame(), missing.string(), {});
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors.front().message.rfind(missing.string() + ": ", 0), 0u)
        << errors.front().message;
    EXPECT_FALSE(std::filesystem::exists(missing.parent_path()));
}

}  // namespace
}  // namespace lpe::render
