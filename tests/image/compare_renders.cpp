// lpe_compare_renders: tests a Monte Carlo render against an independent reference render with a
// per-pixel, Šidák-corrected Z-test that uses the renders' own variance estimates.
//
// The test (after Mitsuba 3's src/render/tests/test_renders.py). For every compared layer L,
// channel c and pixel p, with t the test's and r the reference's pixel mean,
//
//     z = (t - r) / sqrt(max(u_t, u_r * n_r / n_t) + u_r + q_t + q_r),  p-value = erfc(|z| / √2)
//
// where n is a render's samples per pixel (lpe:samples), u the variance of its pixel mean and q the
// variance of its storage rounding (a uniform error of one ulp of half or float: ulp² / 12). The
// reference's variance, scaled to the test's sample count, also bounds the test's own from below:
// a few dozen samples often miss a rare bright path (a caustic, a small light seen by BSDF
// sampling) and then report a variance near 0, which a Z-test turns into a false failure. Both
// renders estimate the same per-sample variance, so the max is a better estimate, never a bias.
//
// u comes from the file: the beauty's variance.R/G/B (lpe-render --variance), rounded up to the
// top of its storage's rounding interval (half floats round variances below 3e-8 to 0, and a
// zero variance would make the smallest difference significant). AOV layers have no
// variance layer, and the beauty's variance alone does not bound theirs (a pixel half mirror, half
// wall of equal radiance has a noiseless beauty and a noisy mirror AOV). But every sample's AOV
// value a is a sum of some of the non-negative contributions the beauty b sums, so a² <= b² per
// sample, and over the n samples
//
//     u_aov = (mean(a²) - mean(a)²) / (n - 1) <= (mean(b²) - mean(a)²) / (n - 1)
//           = u_beauty + (mean(b)² - mean(a)²) / (n - 1),
//
// an exact bound from the stored layers. Alpha (primary-ray coverage) lies in [0, 1] per sample,
// so a² <= a and u_alpha <= mean(a) (1 - mean(a)) / (n - 1).
//
// Besides the pixels, each layer and channel's image mean is tested the same way
// (z = Σ (t - r) / sqrt(Σ s²), pixels being independent): it catches small global biases, say a
// 5 % gain, that no single pixel shows. All these tests form one family: with m of them, each
// fails when p < 1 - (1 - alpha)^(1/m) (Šidák), so a correct renderer fails with probability
// alpha (the ctest cases use alpha = 0.01: one spurious failure in a hundred reference updates).
//
// Exit status: 0 pass, 1 fail, 2 bad input (unreadable file, missing layer, overlapping seeds).
#include <CLI/CLI.hpp>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitBadInput = 2;
constexpr float kDiffScale = 16;
constexpr const char* kProgram = "lpe_compare_renders";

struct Options {
    std::string test, ref, out_dir, digest, write_digest;
    double alpha = 0.01;
    std::vector<std::string> layers;
};

/// A bad input, reported as `lpe_compare_renders: error: MESSAGE` with exit status 2.
struct BadInput {
    std::string message;
};

std::string format(const char* pattern, double value) {
    char text[64];
    std::snprintf(text, sizeof text, pattern, value);
    return text;
}

/// One render, every channel read as float, with what the test needs from its header.
struct Render {
    std::string path;
    OIIO::ImageSpec spec;
    std::vector<float> pixels;  ///< interleaved, spec.nchannels per pixel
    int samples = 0;            ///< per pixel

    int channel(const std::string& name) const {
        const auto& names = spec.channelnames;
        const auto at = std::find(names.begin(), names.end(), name);
        return at == names.end() ? -1 : int(at - names.begin());
    }
    double value(std::size_t pixel, int channel) const {
        return pixels[pixel * std::size_t(spec.nchannels) + std::size_t(channel)];
    }
    std::string attribute(const std::string& name) const {
        return std::string(spec.get_string_attribute(name));
    }
    /// AOV names from the lpe:aov:NAME attributes, in header order.
    std::vector<std::string> aov_names() const {
        std::vector<std::string> names;
        for (const OIIO::ParamValue& p : spec.extra_attribs) {
            const std::string key = p.name().string();
            if (key.rfind("lpe:aov:", 0) == 0) {
                names.push_back(key.substr(8));
            }
        }
        return names;
    }
};

Render read_render(const std::string& path) {
    Render r;
    r.path = path;
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        throw BadInput{path + ": cannot read: " + OIIO::geterror()};
    }
    r.spec = in->spec();
    r.pixels.resize(r.spec.image_pixels() * std::size_t(r.spec.nchannels));
    if (!in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::FLOAT, r.pixels.data())) {
        throw BadInput{path + ": cannot read the pixels: " + in->geterror()};
    }
    r.samples = r.spec.get_int_attribute("lpe:samples", 0);
    if (r.samples < 2) {
        throw BadInput{path + ": lpe:samples is missing or below 2: not an lpe-render output"};
    }
    if (r.spec.get_int_attribute("lpe:partial", 0) != 0) {
        throw BadInput{path + ": a partial (interrupted) render"};
    }
    for (const char* c : {"R", "G", "B", "A", "variance.R", "variance.G", "variance.B"}) {
        if (r.channel(c) < 0) {
            throw BadInput{path + ": no channel " + c + " (render with --variance)"};
        }
    }
    return r;
}

/// The spacing of the channel's storage type (half or float) at x.
double ulp(const Render& r, int channel, double x) {
    const bool half = r.spec.channelformat(channel) == OIIO::TypeDesc::HALF;
    const int mantissa_bits = half ? 10 : 23, min_exponent = half ? -14 : -126;
    int exponent = 0;
    std::frexp(x, &exponent);  // |x| = f 2^exponent, f in [0.5, 1)
    const int e = x == 0 ? min_exponent : std::max(exponent - 1, min_exponent);
    return std::ldexp(1.0, e - mantissa_bits);
}

/// The variance of a stored value's rounding error, uniform over one ulp.
double rounding_variance(const Render& r, int channel, double x) {
    const double u = ulp(r, channel, x);
    return u * u / 12;
}

/// A stored variance, rounded up to the top of its rounding interval: in half floats, small
/// variances (below 3e-8) round to 0, and a zero variance would make any difference significant.
double stored_variance(const Render& r, std::size_t pixel, int channel) {
    const double v = r.value(pixel, channel);
    return v + ulp(r, channel, v) / 2;
}

enum class LayerKind { Beauty, Alpha, Aov };

/// A compared layer; per channel, the channel indices its variance bound reads in one file.
struct Layer {
    std::string name;
    LayerKind kind = LayerKind::Aov;
    std::vector<std::string> channel_names;  ///< "R", "A", "coat.G", ...

    struct Indices {
        int value = -1, beauty = -1, variance = -1;
    };
    Indices indices(const Render& r, std::size_t c) const {
        const std::string rgb = std::string(1, channel_names[c].back());
        return {r.channel(channel_names[c]), r.channel(rgb), r.channel("variance." + rgb)};
    }
};

/// The variance of a pixel mean (the beauty's estimate) or its upper bound (see the top).
double mean_variance(const Render& r, LayerKind kind, const Layer::Indices& i, std::size_t p) {
    const double n = r.samples, m = r.value(p, i.value);
    switch (kind) {
        case LayerKind::Beauty:
            return stored_variance(r, p, i.variance);
        case LayerKind::Alpha:
            return std::max(0.0, m * (1 - m)) / (n - 1);
        case LayerKind::Aov:
            break;
    }
    const double b = r.value(p, i.beauty);
    return stored_variance(r, p, i.variance) + std::max(0.0, b * b - m * m) / (n - 1);
}

/// The layers to compare: --layers, or beauty, alpha and every AOV of the reference.
std::vector<Layer> select_layers(const Render& test, const Render& ref, const Options& o) {
    const std::vector<std::string> test_aovs = test.aov_names(), ref_aovs = ref.aov_names();
    std::vector<std::string> names = o.layers;
    if (names.empty()) {
        if (test_aovs != ref_aovs) {
            throw BadInput{test.path + " and " + ref.path
                           + " have different AOVs: the reference is stale (LPE_UPDATE_REFS=1)"};
        }
        names = {"beauty", "alpha"};
        names.insert(names.end(), ref_aovs.begin(), ref_aovs.end());
    }
    std::vector<Layer> layers;
    for (const std::string& name : names) {
        if (name == "beauty") {
            layers.push_back({name, LayerKind::Beauty, {"R", "G", "B"}});
            continue;
        }
        if (name == "alpha") {
            layers.push_back({name, LayerKind::Alpha, {"A"}});
            continue;
        }
        for (const Render* r : {&test, &ref}) {
            if (r->attribute("lpe:aov:" + name).empty()) {
                throw BadInput{r->path + ": no AOV layer '" + name + "'"};
            }
        }
        if (test.attribute("lpe:aov:" + name) != ref.attribute("lpe:aov:" + name)) {
            throw BadInput{"AOV '" + name + "' is " + test.attribute("lpe:aov:" + name)
                           + " in the test but " + ref.attribute("lpe:aov:" + name)
                           + " in the reference"};
        }
        layers.push_back({name, LayerKind::Aov, {name + ".R", name + ".G", name + ".B"}});
    }
    return layers;
}

void check_comparable(const Render& test, const Render& ref) {
    const OIIO::ImageSpec &a = test.spec, &b = ref.spec;
    if (a.width != b.width || a.height != b.height || a.x != b.x || a.y != b.y) {
        throw BadInput{test.path + " is " + std::to_string(a.width) + "x" + std::to_string(a.height)
                       + ", " + ref.path + " is " + std::to_string(b.width) + "x"
                       + std::to_string(b.height) + " (or their windows differ)"};
    }
    const std::string seed = test.attribute("lpe:seed");
    if (!seed.empty() && seed == ref.attribute("lpe:seed")) {
        throw BadInput{"both renders use seed " + seed
                       + ": their samples overlap, so the reference is not independent"};
    }
    for (const char* key : {"lpe:scene", "lpe:integrator", "lpe:max_depth"}) {
        if (test.attribute(key) != ref.attribute(key)) {
            std::cout << "note: the settings differ: " << key << " is '" << test.attribute(key)
                      << "' in the test, '" << ref.attribute(key) << "' in the reference\n";
        }
    }
}

/// The |z| above which a two-sided p-value is below `p`: solves erfc(z / √2) = p.
double critical_z(double p) {
    double lo = 0, hi = 40;
    for (int i = 0; i < 100; ++i) {
        const double mid = (lo + hi) / 2;
        (std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
    }
    return hi;
}

struct LayerResult {
    int failing_pixels = 0;
    double worst_z = 0;
    int worst_x = 0, worst_y = 0;
    char worst_channel = ' ';  ///< R, G, B or A
    double worst_mean_z = 0;   ///< the largest |z| of a channel's image mean, signed
};

/// The per-pixel and image-mean tests of one layer; marks failing pixels in `mask`.
LayerResult test_layer(const Render& test,
                       const Render& ref,
                       const Layer& layer,
                       double z_limit,
                       std::vector<std::uint8_t>& mask) {
    LayerResult result;
    const std::size_t pixels = test.spec.image_pixels();
    const double scale = double(ref.samples) / double(test.samples);
    std::vector<std::uint8_t> failed(pixels, 0);
    for (std::size_t c = 0; c < layer.channel_names.size(); ++c) {
        const Layer::Indices it = layer.indices(test, c), ir = layer.indices(ref, c);
        double sum_difference = 0, sum_variance = 0;
        for (std::size_t p = 0; p < pixels; ++p) {
            const double t = test.value(p, it.value), r = ref.value(p, ir.value);
            const double u_t = mean_variance(test, layer.kind, it, p);
            const double u_r = mean_variance(ref, layer.kind, ir, p);
            const double variance = std::max(u_t, u_r * scale) + u_r
                                    + rounding_variance(test, it.value, t)
                                    + rounding_variance(ref, ir.value, r);
            double z = t == r ? 0.0 : (t - r) / std::sqrt(variance);
            if (std::isnan(z)) {
                z = HUGE_VAL;  // a NaN pixel, or a NaN variance: the worst possible z
            }
            sum_difference += t - r;
            sum_variance += variance;
            if (std::abs(z) > z_limit) {
                failed[p] = 1;
            }
            if (std::abs(z) > std::abs(result.worst_z)) {
                result.worst_z = z;
                result.worst_x = test.spec.x + int(p % std::size_t(test.spec.width));
                result.worst_y = test.spec.y + int(p / std::size_t(test.spec.width));
                result.worst_channel = layer.channel_names[c].back();
            }
        }
        double mean_z = sum_difference == 0 ? 0 : sum_difference / std::sqrt(sum_variance);
        if (std::isnan(mean_z)) {
            mean_z = HUGE_VAL;
        }
        if (std::abs(mean_z) > std::abs(result.worst_mean_z)) {
            result.worst_mean_z = mean_z;
        }
    }
    for (std::size_t p = 0; p < pixels; ++p) {
        result.failing_pixels += failed[p];
        mask[p] = std::max(mask[p], std::uint8_t(failed[p] * 255));
    }
    return result;
}

/// Writes through a temporary file beside `path`, renamed into place.
template <typename Write>
void write_atomically(const fs::path& path, Write write) {
    const fs::path temporary =
        path.parent_path() / ("." + path.stem().string() + ".partial" + path.extension().string());
    std::error_code ec;
    if (write(temporary)) {
        fs::rename(temporary, path, ec);
        if (!ec) {
            return;
        }
    }
    fs::remove(temporary, ec);
    throw BadInput{path.string() + ": cannot write"};
}

void write_image(const fs::path& path, const OIIO::ImageSpec& spec, const void* pixels) {
    write_atomically(path, [&](const fs::path& to) {
        auto out = OIIO::ImageOutput::create(to.string());
        return out && out->open(to.string(), spec) && out->write_image(spec.format, pixels)
               && out->close();
    });
}

/// The failure report: both renders, |test - ref| × 16 of the compared channels, the mask.
std::vector<fs::path> write_failure_images(const Render& test,
                                           const Render& ref,
                                           const std::vector<Layer>& layers,
                                           const std::vector<std::uint8_t>& mask,
                                           const fs::path& dir) {
    fs::create_directories(dir);
    const std::string stem = fs::path(test.path).stem().string();
    const std::vector<fs::path> paths = {dir / (stem + ".test.exr"), dir / (stem + ".ref.exr"),
                                         dir / (stem + ".diff_x16.exr"),
                                         dir / (stem + ".fail_mask.png")};
    for (int i = 0; i < 2; ++i) {
        const std::string& from = i == 0 ? test.path : ref.path;
        write_atomically(paths[i], [&](const fs::path& to) {
            std::error_code ec;
            return fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
        });
    }
    OIIO::ImageSpec spec(test.spec.width, test.spec.height, 0, OIIO::TypeDesc::FLOAT);
    spec.x = test.spec.x, spec.y = test.spec.y;
    std::vector<std::pair<int, int>> channels;  // (test, ref) indices
    for (const Layer& layer : layers) {
        for (std::size_t c = 0; c < layer.channel_names.size(); ++c) {
            spec.channelnames.push_back(layer.channel_names[c]);
            channels.emplace_back(layer.indices(test, c).value, layer.indices(ref, c).value);
        }
    }
    spec.nchannels = int(channels.size());
    std::vector<float> diff;
    for (std::size_t p = 0; p < test.spec.image_pixels(); ++p) {
        for (const auto& [t, r] : channels) {
            diff.push_back(kDiffScale * float(std::abs(test.value(p, t) - ref.value(p, r))));
        }
    }
    write_image(paths[2], spec, diff.data());
    OIIO::ImageSpec mask_spec(test.spec.width, test.spec.height, 1, OIIO::TypeDesc::UINT8);
    write_image(paths[3], mask_spec, mask.data());
    return paths;
}

/// The exact check: the test's pixel hash against the same-seed render's (informative only).
void check_digest(const Options& o) {
    const std::string hash = OIIO::ImageBufAlgo::computePixelHashSHA1(OIIO::ImageBuf(o.test));
    if (!o.write_digest.empty()) {
        write_atomically(o.write_digest, [&](const fs::path& to) {
            return bool(std::ofstream(to) << hash << "\n");
        });
        std::cout << "exact: wrote the pixel hash " << hash << " to " << o.write_digest << "\n";
    }
    if (o.digest.empty()) {
        return;
    }
    std::string expected;
    if (!(std::ifstream(o.digest) >> expected)) {
        std::cout << "exact: no same-seed pixel hash in " << o.digest << "\n";
    } else if (expected == hash) {
        std::cout << "exact: identical to the same-seed render (sha1 " << hash << ")\n";
    } else {
        std::cout << "exact: not identical to the same-seed render (sha1 " << hash << ", was "
                  << expected << "); expected after renderer, compiler or CPU changes: the "
                  << "z-test decides\n";
    }
}

int run(const Options& o) {
    const Render test = read_render(o.test), ref = read_render(o.ref);
    std::cout << kProgram << ": " << test.path << " (" << test.samples << " spp, seed "
              << test.attribute("lpe:seed") << ") against " << ref.path << " (" << ref.samples
              << " spp, seed " << ref.attribute("lpe:seed") << ")\n";
    check_comparable(test, ref);
    const std::vector<Layer> layers = select_layers(test, ref, o);
    check_digest(o);

    // One family: every pixel of every channel, plus each channel's image mean.
    std::size_t channels = 0;
    for (const Layer& layer : layers) {
        channels += layer.channel_names.size();
    }
    const double tests = double(channels) * double(test.spec.image_pixels() + 1);
    const double p_limit = -std::expm1(std::log1p(-o.alpha) / tests);
    const double z_limit = critical_z(p_limit);
    std::cout
        << "z-test: " << test.spec.width << "x" << test.spec.height << " pixels, " << channels
        << " channels: " << std::size_t(tests) << " tests; family-wise alpha " << o.alpha
        << " (Šidák): a test fails when p < " << format("%.3g", p_limit) << ", i.e. |z| > "
        << format("%.2f", z_limit) << "\n"
        << "  layer                failing pixels   worst z  at pixel  channel        p   mean z\n";

    std::vector<std::uint8_t> mask(test.spec.image_pixels(), 0);
    int failing_pixels = 0, failing_means = 0;
    for (const Layer& layer : layers) {
        const LayerResult r = test_layer(test, ref, layer, z_limit, mask);
        const bool mean_fails = std::abs(r.worst_mean_z) > z_limit;
        failing_pixels += r.failing_pixels;
        failing_means += mean_fails ? 1 : 0;
        const double p = std::erfc(std::abs(r.worst_z) / std::sqrt(2.0));
        char where[32] = "  -        -";  // no pixel differs at all
        if (r.worst_z != 0) {
            std::snprintf(where, sizeof where, "%3d,%-3d   %c", r.worst_x, r.worst_y,
                          r.worst_channel);
        }
        char row[200];
        std::snprintf(row, sizeof row, "  %-20s %14d %9.2f  %s       %8.2g %+8.2f%s\n",
                      layer.name.c_str(), r.failing_pixels, r.worst_z, where, p, r.worst_mean_z,
                      mean_fails ? "  FAIL" : "");
        std::cout << row;
    }
    if (failing_pixels == 0 && failing_means == 0) {
        std::cout << "result: pass\n";
        return kExitPass;
    }
    std::cout << "result: FAIL: failing pixels " << failing_pixels
              << " (summed over layers; the mask shows them), failing image means " << failing_means
              << "\n";
    if (o.out_dir.empty()) {
        return kExitFail;
    }
    try {
        for (const fs::path& path : write_failure_images(test, ref, layers, mask, o.out_dir)) {
            std::cout << "  wrote " << path.string() << "\n";
        }
    } catch (const std::exception& e) {
        std::cout << "  cannot write the failure images: " << e.what() << "\n";
    } catch (const BadInput& e) {
        std::cout << "  cannot write the failure images: " << e.message << "\n";
    }
    return kExitFail;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"lpe_compare_renders: Z-test of a render against an independent reference"};
    Options o;
    app.add_option("--test", o.test, "The render under test (EXR from lpe-render --variance)")
        ->required();
    app.add_option("--ref", o.ref, "The reference: another seed, more samples")->required();
    app.add_option("--alpha", o.alpha, "Family-wise significance level")
        ->check(CLI::Range(1e-12, 0.5))
        ->capture_default_str();
    app.add_option("--out-dir", o.out_dir, "Where a failure writes its images");
    app.add_option("--layers", o.layers, "Layers to compare (default: beauty, alpha, all AOVs)")
        ->delimiter(',');
    app.add_option("--digest", o.digest, "File with the same-seed render's pixel hash");
    app.add_option("--write-digest", o.write_digest, "Write the test's pixel hash to this file");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << kProgram << ": error: " << e.what() << "\n";
        return kExitBadInput;
    }
    try {
        return run(o);
    } catch (const BadInput& e) {
        std::cout << std::flush;
        std::cerr << kProgram << ": error: " << e.message << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cout << std::flush;
        std::cerr << kProgram << ": error: " << e.what() << "\n";
        return kExitBadInput;
    }
}
