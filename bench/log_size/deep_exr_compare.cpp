// deep_exr_compare: writes a path log as a deep scanline OpenEXR and compares it with the .lpl.
//
// Each pixel-key entry becomes one deep sample: R G B (half or float) the entry's mean over the
// samples, A = 0, and the log's key id in a `key` channel stored natively as UINT. One last
// sample per pixel carries the coverage (RGB 0, A the mean coverage, key 0xFFFFFFFF), so that
// OIIO's front-to-back flatten, which is a plain sum while A = 0, gives the beauty with its
// alpha. The tables that give keys meaning (INFO, the vertex kinds, the key table) go into
// string attributes, since a deep EXR has no other place for them.
//
// Prints one CSV row per format: size, the CPU time to write it from a PathLog in memory and to
// read it back into one (best of --repeat, on --threads threads), and the checks: the round trip of keys and values,
// and the deep-to-flat sum against the log's beauty.
#include "lpe/path_log.h"
#include "lpe/path_notation.h"

#include <OpenImageIO/deepdata.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace {

using lpe::KindId;
using lpe::LogValue;
using lpe::PathKey;
using lpe::PathLog;

constexpr std::uint32_t kCoverageKey = 0xFFFFFFFFu;
constexpr int kKeyChannel = 4;

struct Options {
    std::string log_path;
    std::string out_dir;
    int threads = 1;
    int repeat = 3;
    bool header = false;
    std::string verify_reference;  ///< --verify REFERENCE CANDIDATE
    std::string verify_candidate;
};

/// What one format costs and whether it kept the data.
struct Result {
    std::string format;
    std::uintmax_t bytes = 0;
    std::size_t table_bytes = 0;  ///< of that, the tables (EXR: the string attributes)
    double write_seconds = 0;
    double read_seconds = 0;
    double values_max_rel = 0;   ///< an entry's RGB error over its pixel's largest channel
    std::size_t underflows = 0;  ///< entries with a channel that became 0
    bool keys_exact = true;      ///< round trip of every entry's key and of the key table
    double flatten_max_rel = 0;  ///< deep-to-flat (or log) beauty against the log's beauty
    double alpha_max_abs = 0;
};

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The process's CPU time (every thread's) of the best of `repeat` runs: on a shared machine a
// wall clock also counts the time other processes had the core.
double seconds_of(const std::function<void()>& work, int repeat) {
    double best = 1e30;
    for (int i = 0; i < repeat; ++i) {
        const double start = cpu_seconds();
        work();
        best = std::min(best, cpu_seconds() - start);
    }
    return best;
}

[[noreturn]] void fail(const std::string& message) {
    std::cerr << "deep_exr_compare: error: " << message << "\n";
    std::exit(1);
}

// Keys as text, one a line: prefix ids, middle ids, middle length, last (-1: exact), emitter.
std::string keys_text(const std::vector<PathKey>& keys) {
    std::ostringstream out;
    auto ids = [&](const std::vector<KindId>& v) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            out << (i ? "," : "") << v[i];
        }
    };
    for (const PathKey& key : keys) {
        ids(key.prefix);
        out << '|';
        ids(key.middle);
        out << '|' << key.middle_length << '|' << key.last << '|' << key.emitter << '\n';
    }
    return out.str();
}

std::vector<PathKey> parse_keys_text(const std::string& text) {
    std::vector<PathKey> keys;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        PathKey key;
        std::istringstream fields(line);
        std::string field[5];
        for (std::string& f : field) {
            std::getline(fields, f, '|');
        }
        auto ids = [](const std::string& s, std::vector<KindId>& out) {
            std::istringstream in(s);
            for (std::string id; std::getline(in, id, ',');) {
                out.push_back(KindId(std::stoul(id)));
            }
        };
        ids(field[0], key.prefix);
        ids(field[1], key.middle);
        key.middle_length = std::uint16_t(std::stoul(field[2]));
        key.last = std::int32_t(std::stol(field[3]));
        key.emitter = KindId(std::stoul(field[4]));
        keys.push_back(std::move(key));
    }
    return keys;
}

double relative(double a, double b) {
    const double scale = std::max({std::fabs(a), std::fabs(b), 1e-30});
    return std::fabs(a - b) / scale;
}

// The log's beauty and coverage per pixel as means over the samples.
struct Flat {
    std::vector<LogValue> rgb;
    std::vector<float> alpha;
};

Flat mean_beauty(const PathLog& log) {
    const float n = float(log.info.samples());
    Flat flat{lpe::log_beauty(log), log.alpha};
    for (LogValue& v : flat.rgb) {
        v.r /= n, v.g /= n, v.b /= n;
    }
    for (float& a : flat.alpha) {
        a /= n;
    }
    return flat;
}

void compare_flat(const Flat& got, const Flat& want, Result& r) {
    for (std::size_t p = 0; p < want.rgb.size(); ++p) {
        r.flatten_max_rel = std::max({r.flatten_max_rel, relative(got.rgb[p].r, want.rgb[p].r),
                                      relative(got.rgb[p].g, want.rgb[p].g),
                                      relative(got.rgb[p].b, want.rgb[p].b)});
        r.alpha_max_abs =
            std::max(r.alpha_max_abs, double(std::fabs(got.alpha[p] - want.alpha[p])));
    }
}

// Keys must round-trip exactly; values are compared to their pixel's beauty, the scale at which
// an AOV sees their error (a half-float sample can also underflow to zero on its own).
void compare_entries(const PathLog& got, const PathLog& want, Result& r) {
    r.keys_exact =
        got.keys == want.keys && got.offsets == want.offsets && got.entry_keys == want.entry_keys;
    if (!r.keys_exact) {
        return;
    }
    const std::vector<LogValue> beauty = lpe::log_beauty(want);
    for (std::size_t p = 0; p + 1 < want.offsets.size(); ++p) {
        const double scale =
            std::max({std::fabs(beauty[p].r), std::fabs(beauty[p].g), std::fabs(beauty[p].b)});
        for (std::uint64_t e = want.offsets[p]; e < want.offsets[p + 1]; ++e) {
            const LogValue& a = got.entry_values[e];
            const LogValue& b = want.entry_values[e];
            const double error =
                std::max({std::fabs(a.r - b.r), std::fabs(a.g - b.g), std::fabs(a.b - b.b)});
            r.values_max_rel = std::max(r.values_max_rel, scale > 0 ? error / scale : error);
            const bool lost =
                (a.r == 0 && b.r != 0) || (a.g == 0 && b.g != 0) || (a.b == 0 && b.b != 0);
            r.underflows += lost ? 1 : 0;
        }
    }
}

// The format version in an .lpl's signature ("LPELOG2\n"): '1' or '2'.
char lpl_signature_version(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char signature[8] = {};
    in.read(signature, sizeof signature);
    return signature[6];
}

// The bytes of the .lpl that hold the tables: the signature and the INFO, KIND and KEYS
// sections (each a 24-byte header, the compressed stream and one or two CRCs; docs/pathlog.md).
std::size_t lpl_table_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t at = 8, tables = 8;
    const std::size_t trailer = file.size() > 6 && file[6] == '1' ? 4 : 8;  // v1: one CRC, v2: two
    while (at + 24 <= file.size()) {
        const std::string tag = file.substr(at, 4);
        std::uint64_t stored = 0;
        for (int i = 7; i >= 0; --i) {
            stored = (stored << 8) | std::uint8_t(file[at + 8 + std::size_t(i)]);
        }
        const std::size_t section = 24 + std::size_t(stored) + trailer;
        if (tag == "INFO" || tag == "KIND" || tag == "KEYS") {
            tables += section;
        }
        at += section;
    }
    return tables;
}

Result measure_lpl(const PathLog& log, const Options& o) {
    Result r;
    const std::string path = o.out_dir + "/compare.lpl";
    r.write_seconds = seconds_of(
        [&] {
            if (!lpe::write_path_log(log, path).empty()) {
                fail("cannot write " + path);
            }
        },
        o.repeat);
    r.bytes = std::filesystem::file_size(path);
    r.table_bytes = lpl_table_bytes(path);
    // Named by the version the writer of this build wrote (the signature's digit), whatever the
    // version of the log it read.
    r.format = std::string("lpl-v") + lpl_signature_version(path);
    PathLog back;
    r.read_seconds = seconds_of(
        [&] {
            lpe::Expected<PathLog> read = lpe::read_path_log(path);
            if (!read) {
                fail(read.errors().front().message);
            }
            back = std::move(*read);
        },
        o.repeat);
    compare_entries(back, log, r);
    r.keys_exact = r.keys_exact && back.alpha == log.alpha;
    Flat got = mean_beauty(back);
    compare_flat(got, mean_beauty(log), r);
    return r;
}

OIIO::ImageSpec deep_spec(const PathLog& log, OIIO::TypeDesc rgba) {
    const lpe::PathLogInfo& i = log.info;
    OIIO::ImageSpec spec(i.window_width(), i.window_height(), 5, rgba);
    spec.x = i.x0, spec.y = i.y0;
    spec.full_width = i.width, spec.full_height = i.height;
    spec.deep = true;
    spec.channelnames = {"R", "G", "B", "A", "key"};
    spec.channelformats = {rgba, rgba, rgba, rgba, OIIO::TypeDesc::UINT};
    spec.alpha_channel = 3;
    spec.attribute("compression", "zips");
    return spec;
}

// The tables as string attributes; returns their size in bytes.
std::size_t add_tables(const PathLog& log, OIIO::ImageSpec& spec) {
    const lpe::PathLogInfo& i = log.info;
    std::ostringstream info;
    info << "window=" << i.x0 << "," << i.y0 << "," << i.x1 << "," << i.y1
         << "\nsamples=" << i.sample_begin << ":" << i.sample_end
         << "\nprefix_length=" << i.prefix_length << "\nmax_depth=" << i.max_depth
         << "\nseed=" << i.seed << "\nintegrator=" << i.integrator << "\nscene=" << i.scene
         << "\ncamera_kind=" << i.camera << "\n";
    std::string kinds;
    for (const lpe::Vertex& v : i.kinds.kinds()) {
        kinds += lpe::format_vertex(v) + "\n";
    }
    const std::string keys = keys_text(log.keys);
    spec.attribute("lpe:info", info.str());
    spec.attribute("lpe:kinds", kinds);
    spec.attribute("lpe:keys", keys);
    return info.str().size() + kinds.size() + keys.size();
}

void fill_deep(const PathLog& log, OIIO::DeepData& dd) {
    const std::size_t pixels = log.info.window_pixels();
    const float n = float(log.info.samples());
    std::vector<unsigned int> counts(pixels);
    for (std::size_t p = 0; p < pixels; ++p) {
        counts[p] = unsigned(log.offsets[p + 1] - log.offsets[p] + 1);
    }
    dd.set_all_samples(counts);
    for (std::size_t p = 0; p < pixels; ++p) {
        const auto pixel = std::int64_t(p);
        int s = 0;
        for (std::uint64_t e = log.offsets[p]; e < log.offsets[p + 1]; ++e, ++s) {
            const LogValue& v = log.entry_values[e];
            dd.set_deep_value(pixel, 0, s, v.r / n);
            dd.set_deep_value(pixel, 1, s, v.g / n);
            dd.set_deep_value(pixel, 2, s, v.b / n);
            dd.set_deep_value(pixel, 3, s, 0.0f);
            dd.set_deep_value(pixel, kKeyChannel, s, log.entry_keys[e]);
        }
        for (int c = 0; c < 3; ++c) {
            dd.set_deep_value(pixel, c, s, 0.0f);
        }
        dd.set_deep_value(pixel, 3, s, log.alpha[p] / n);
        dd.set_deep_value(pixel, kKeyChannel, s, kCoverageKey);
    }
}

// Reads a deep EXR written by measure_exr back into a PathLog, with the checks an lpe reader
// would make (a known key for every sample, finite values); false and a message on failure.
bool read_exr(const std::string& path, PathLog& log, std::string& error) {
    auto in = OIIO::ImageInput::open(path);
    OIIO::DeepData dd;
    if (!in || !in->read_native_deep_image(0, 0, dd)) {
        error = "cannot read: " + OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    log = PathLog{};
    int samples[2] = {0, 0};
    const std::string info = spec.get_string_attribute("lpe:info");
    const std::size_t at = info.find("samples=");
    if (spec.nchannels != 5 || at == std::string::npos
        || std::sscanf(info.c_str() + at, "samples=%d:%d", &samples[0], &samples[1]) != 2
        || samples[1] <= samples[0]) {
        error = "not a path-log deep EXR (channels or lpe:info)";
        return false;
    }
    log.info.sample_begin = samples[0], log.info.sample_end = samples[1];
    try {
        log.keys = parse_keys_text(spec.get_string_attribute("lpe:keys"));
    } catch (const std::exception&) {
        error = "malformed lpe:keys attribute";
        return false;
    }
    const float n = float(log.info.samples());
    log.offsets.push_back(0);
    for (std::int64_t p = 0; p < dd.pixels(); ++p) {
        const int count = dd.samples(p);
        for (int s = 0; s < count; ++s) {
            const std::uint32_t key = dd.deep_value_uint(p, kKeyChannel, s);
            const LogValue v{dd.deep_value(p, 0, s) * n, dd.deep_value(p, 1, s) * n,
                             dd.deep_value(p, 2, s) * n};
            if (!std::isfinite(v.r) || !std::isfinite(v.g) || !std::isfinite(v.b)
                || (key != kCoverageKey && key >= log.keys.size())) {
                error = "an unknown key or a value that is not finite";
                return false;
            }
            if (key == kCoverageKey) {
                log.alpha.push_back(dd.deep_value(p, 3, s) * n);
                continue;
            }
            log.entry_keys.push_back(key);
            log.entry_values.push_back(v);
        }
        log.offsets.push_back(log.entry_keys.size());
    }
    return true;
}

bool read_any(const std::string& path, PathLog& log, std::string& error) {
    if (std::filesystem::path(path).extension() == ".exr") {
        return read_exr(path, log, error);
    }
    lpe::Expected<PathLog> read = lpe::read_path_log(path);
    if (!read) {
        error = read.errors().front().message;
        return false;
    }
    log = std::move(*read);
    return true;
}

bool same_data(const PathLog& a, const PathLog& b) {
    auto same_values = [](const LogValue& x, const LogValue& y) {
        return std::memcmp(&x, &y, sizeof x) == 0;
    };
    return a.keys == b.keys && a.offsets == b.offsets && a.entry_keys == b.entry_keys
           && a.alpha == b.alpha
           && std::equal(a.entry_values.begin(), a.entry_values.end(), b.entry_values.begin(),
                         b.entry_values.end(), same_values);
}

// --verify: whether CANDIDATE (a damaged copy of REFERENCE, same format) is refused (3), read
// as the same data (0) or read as different data without an error (4).
int verify(const std::string& reference, const std::string& candidate) {
    PathLog want, got;
    std::string error;
    if (!read_any(reference, want, error)) {
        fail(reference + ": " + error);
    }
    if (!read_any(candidate, got, error)) {
        std::cerr << "deep_exr_compare: refused: " << error << "\n";
        return 3;
    }
    return same_data(got, want) ? 0 : 4;
}

Result measure_exr(const PathLog& log, const Options& o, OIIO::TypeDesc rgba, const char* name) {
    Result r;
    r.format = name;
    const std::string path = o.out_dir + "/compare_" + name + ".exr";
    r.write_seconds = seconds_of(
        [&] {
            OIIO::ImageSpec spec = deep_spec(log, rgba);
            r.table_bytes = add_tables(log, spec);
            OIIO::DeepData dd;
            dd.init(spec);
            fill_deep(log, dd);
            auto out = OIIO::ImageOutput::create(path);
            if (!out || !out->open(path, spec) || !out->write_deep_image(dd) || !out->close()) {
                fail("cannot write " + path + ": " + OIIO::geterror());
            }
        },
        o.repeat);
    r.bytes = std::filesystem::file_size(path);
    PathLog back;
    r.read_seconds = seconds_of(
        [&] {
            std::string error;
            if (!read_exr(path, back, error)) {
                fail(path + ": " + error);
            }
        },
        o.repeat);
    compare_entries(back, log, r);
    r.keys_exact = r.keys_exact && back.alpha.size() == log.alpha.size();

    // The deep-to-flat sum, by OIIO's flatten (Nuke's DeepToImage does the same).
    OIIO::ImageBuf deep(path);
    OIIO::ImageBuf flat = OIIO::ImageBufAlgo::flatten(deep);
    if (flat.has_error() || flat.spec().nchannels < 4) {
        fail("flatten " + path + ": " + flat.geterror());
    }
    const lpe::PathLogInfo& i = log.info;
    Flat got{std::vector<LogValue>(i.window_pixels()), std::vector<float>(i.window_pixels())};
    for (int y = i.y0; y < i.y1; ++y) {
        for (int x = i.x0; x < i.x1; ++x) {
            const std::size_t p =
                std::size_t(y - i.y0) * std::size_t(i.window_width()) + std::size_t(x - i.x0);
            got.rgb[p] = {flat.getchannel(x, y, 0, 0), flat.getchannel(x, y, 0, 1),
                          flat.getchannel(x, y, 0, 2)};
            got.alpha[p] = flat.getchannel(x, y, 0, 3);
        }
    }
    compare_flat(got, mean_beauty(log), r);
    return r;
}

void print_row(const PathLog& log, const Options& o, const Result& r) {
    const double pixels = double(log.info.window_pixels());
    const double entries = double(log.entry_keys.size());
    std::printf("%s,%d,%d,%d,%.0f,%.0f,%s,%ju,%zu,%.1f,%.2f,%.4f,%.4f,%s,%.3g,%zu,%.3g,%.3g\n",
                std::filesystem::path(o.log_path).filename().c_str(), log.info.samples(),
                log.info.max_depth, log.info.prefix_length, pixels, entries, r.format.c_str(),
                r.bytes, r.table_bytes, double(r.bytes) / pixels, double(r.bytes) / entries,
                r.write_seconds, r.read_seconds, r.keys_exact ? "true" : "false", r.values_max_rel,
                r.underflows, r.flatten_max_rel, r.alpha_max_abs);
}

Options parse_options(int argc, char** argv) {
    Options o;
    std::vector<std::string> positional;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--header") {
            o.header = true;
        } else if (arg == "--verify" && a + 2 < argc) {
            o.verify_reference = argv[++a];
            o.verify_candidate = argv[++a];
        } else if ((arg == "--threads" || arg == "--repeat") && a + 1 < argc) {
            (arg == "--threads" ? o.threads : o.repeat) = std::max(1, std::atoi(argv[++a]));
        } else {
            positional.push_back(arg);
        }
    }
    if (!o.header && o.verify_reference.empty() && positional.size() != 2) {
        std::cerr << "usage: deep_exr_compare [--threads N] [--repeat N] LOG.lpl OUT_DIR\n"
                     "       deep_exr_compare --header\n"
                     "       deep_exr_compare --verify REFERENCE CANDIDATE\n";
        std::exit(2);
    }
    if (positional.size() == 2) {
        o.log_path = positional[0], o.out_dir = positional[1];
    }
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse_options(argc, argv);
    if (o.header) {
        std::printf(
            "log,spp,max_depth,k,pixels,entries,format,bytes,table_bytes,bytes_per_pixel,"
            "bytes_per_entry,write_seconds,read_seconds,keys_exact,values_max_rel,underflows,"
            "flatten_max_rel,alpha_max_abs\n");
        return 0;
    }
    OIIO::attribute("threads", o.threads);
    OIIO::attribute("exr_threads", o.threads);
    // The .lpl's writer and reader run their bands on oneTBB's threads: the same limit, so that
    // both formats are timed on as many threads (one by default).
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    std::size_t(o.threads));
    if (!o.verify_reference.empty()) {
        return verify(o.verify_reference, o.verify_candidate);
    }
    lpe::Expected<PathLog> log = lpe::read_path_log(o.log_path);
    if (!log) {
        fail(log.errors().front().message);
    }
    std::filesystem::create_directories(o.out_dir);
    print_row(*log, o, measure_lpl(*log, o));
    print_row(*log, o, measure_exr(*log, o, OIIO::TypeDesc::HALF, "deep-exr-half"));
    print_row(*log, o, measure_exr(*log, o, OIIO::TypeDesc::FLOAT, "deep-exr-float"));
    return 0;
}
