// Writing and reading .lpl files (docs/pathlog.md): version 2 is written, versions 1 and 2 are
// read. The bands are compressed, and inflated and decoded, in parallel; each band is its own
// stream and the results are put together in band order, so the bytes written and the log read
// do not depend on the thread count.
#include "parallel_ranges.h"
#include "path_log_bands.h"
#include "path_log_sections.h"
#include "path_log_tables.h"
#include "progress_counter.h"

#include "lpe/output_file.h"
#include "lpe/path_log.h"

#include <tbb/enumerable_thread_specific.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

namespace lpe {

namespace {

using namespace log_io;

constexpr char kMagicPrefix[6] = {'L', 'P', 'E', 'L', 'O', 'G'};
constexpr int kWrittenVersion = 2;
constexpr int kBandRows = 16;
// Zstandard level 1: the study of docs/pathlog.md 3.12 found higher levels and zlib no smaller
// by more than a percent or two on these payloads, and several times slower.
constexpr int kZstdLevel = 1;

// Runs body(i) for each band i in [0, n) on up to `nthreads` threads (0: all cores), one band
// per task: parallel_ranges with a grain of one.
template <typename Body>
void parallel_for_each(std::size_t n, int nthreads, const Body& body) {
    parallel_ranges(n, 1, nthreads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i != end; ++i) {
            body(i);
        }
    });
}

// The file's bytes, read in pieces of 16 MiB so that a watcher sees the reading advance. The
// counter's total is set to three times the size: reading, inflating and decoding the bands.
std::string whole_file(const std::string& path, bool& ok, ProgressCounter& progress) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    ok = bool(in);
    std::string bytes;
    if (ok) {
        const std::streamoff size = in.tellg();
        in.seekg(0);
        bytes.resize(std::size_t(std::max<std::streamoff>(size, 0)));
        progress.set_total(3 * std::uint64_t(bytes.size()));
        constexpr std::size_t kPiece = std::size_t(16) << 20;
        for (std::size_t at = 0; ok && at < bytes.size(); at += kPiece) {
            const std::size_t n = std::min(kPiece, bytes.size() - at);
            in.read(bytes.data() + at, std::streamsize(n));
            ok = bool(in);
            progress.add(n);
        }
    }
    return bytes;
}

// The bands a window has.
std::size_t band_count(const PathLogInfo& info) {
    return std::size_t(std::max(0, (info.y1 - info.y0 + kBandRows - 1) / kBandRows));
}

// The log's bands as TILE sections, compressed in parallel on up to `nthreads` threads (each band
// its own frame, so the bytes do not depend on the threads). Each thread encodes and compresses
// in buffers of its own that it reuses band after band, and a band keeps only its section's
// bytes: fresh memory for each band's planes and for Zstandard's bound, zero-filled and then
// page-faulted in, cost a tenth of the write's CPU time (bench/README.md).
// Adds the bands' entries to `total`; false when memory runs out.
bool compress_bands(const PathLog& log,
                    int nthreads,
                    std::vector<std::string>& bands,
                    std::uint64_t& total) {
    const PathLogInfo& info = log.info;
    bands.assign(band_count(info), std::string());
    std::vector<std::uint64_t> entries(bands.size(), 0);
    struct Scratch {
        std::string raw, section;
    };
    tbb::enumerable_thread_specific<Scratch> scratch;
    std::atomic<bool> failed{false};
    parallel_for_each(bands.size(), nthreads, [&](std::size_t b) {
        // Nothing may throw out of a TBB task: a failed allocation ends the write.
        try {
            Scratch& mine = scratch.local();
            const int y = info.y0 + int(b) * kBandRows;
            encode_band_v2(log, y, std::min(y + kBandRows, info.y1), mine.raw);
            Reader shape(std::string_view(mine.raw).substr(8, 8));
            shape.u64(entries[b]);
            encode_section("TILE", mine.raw, Codec::Zstd, kZstdLevel, mine.section);
            bands[b] = mine.section;
        } catch (const std::bad_alloc&) {
            failed = true;
        }
    });
    for (const std::uint64_t n : entries) {
        total += n;
    }
    return !failed;
}

}  // namespace

std::vector<Diagnostic> write_path_log(const PathLog& log, const std::string& path, int nthreads) {
    const PathLogInfo& info = log.info;
    if (info.mantissa_bits < kMinMantissaBits || info.mantissa_bits > kFullMantissaBits) {
        return {log_error(path, "cannot write: " + std::to_string(info.mantissa_bits)
                                    + " mantissa bits; the format keeps "
                                    + std::to_string(kMinMantissaBits) + " to "
                                    + std::to_string(kFullMantissaBits))};
    }
    std::string head(kMagicPrefix, sizeof kMagicPrefix);
    head += char('0' + kWrittenVersion);
    head += '\n';
    try {
        head += encode_section("INFO", info_payload(info, kWrittenVersion), Codec::Zstd);
        head += encode_section("KIND", kind_payload(info), Codec::Zstd);
        head += encode_section("KEYS", key_payload(log.keys), Codec::Zstd);
    } catch (const std::bad_alloc&) {
        return {log_error(path, "cannot write: out of memory")};
    }
    if (const std::optional<std::string> problem = output_path_problem(path)) {
        return {log_error(path, *problem)};
    }
    const std::filesystem::path temporary = temporary_output_path(path, ".partial");
    std::vector<std::string> bands;
    std::uint64_t total = 0;
    if (!compress_bands(log, nthreads, bands, total)) {
        return {log_error(path, "cannot write: out of memory")};
    }
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    const auto give_up = [&](const std::string& why) {
        out.close();
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        return std::vector<Diagnostic>{log_error(path, "cannot write: " + why)};
    };
    if (!out) {
        return give_up(std::strerror(errno));  // errno of the open itself, read at once
    }
    out.write(head.data(), std::streamsize(head.size()));
    for (const std::string& band : bands) {
        out.write(band.data(), std::streamsize(band.size()));
    }
    try {
        std::string end;
        put_u64(end, total);
        put_u32(end, std::uint32_t(band_count(info)));
        const std::string tail = encode_section("END ", end, Codec::Zstd);
        out.write(tail.data(), std::streamsize(tail.size()));
    } catch (const std::bad_alloc&) {
        return give_up("out of memory");
    }
    out.close();
    if (!out) {
        return give_up(std::strerror(errno));
    }
    if (const std::optional<std::string> why = move_into_place(temporary, path)) {
        return {log_error(path, *why)};
    }
    return {};
}

namespace {

// The bands of a file whose tables have been read: inflated and decoded on up to `nthreads`
// threads into `log`'s pixel arrays, each allocated once.
class BandReader {
public:
    BandReader(
        const std::string& path, int version, int nthreads, PathLog& log, ProgressCounter& progress)
        : m_path(path),
          m_version(version),
          m_nthreads(nthreads),
          m_log(log),
          m_progress(progress) {}

    /// Reads the bands into the log; `file_entries` is the number of entries the file holds
    /// (END's total), which a version-1 file with repeated keys in a pixel has more of.
    bool read(const std::vector<SectionView>& bands,
              std::uint64_t& file_entries,
              Diagnostic& error);

private:
    bool read_v1(const std::vector<SectionView>& bands,
                 std::uint64_t& file_entries,
                 Diagnostic& error);
    bool read_v2(const std::vector<SectionView>& bands, Diagnostic& error);
    Diagnostic band_error(const SectionView& band, const std::string& why) const {
        return log_error(
            m_path, "corrupt: the band at byte " + std::to_string(band.offset) + " holds " + why);
    }
    Diagnostic continuity_error(const SectionView& band, int row) const {
        return log_error(m_path,
                         "inconsistent tiles: the band at byte " + std::to_string(band.offset)
                             + " does not continue the window at row " + std::to_string(row));
    }
    // The first error by band index, so that the message does not depend on the threads.
    static bool first_error(const std::vector<std::optional<Diagnostic>>& errors,
                            Diagnostic& error) {
        for (const std::optional<Diagnostic>& e : errors) {
            if (e) {
                error = *e;
                return true;
            }
        }
        return false;
    }

    const std::string& m_path;
    int m_version;
    int m_nthreads;
    PathLog& m_log;
    ProgressCounter& m_progress;  ///< each band counts its stored size when inflated and decoded
};

bool BandReader::read(const std::vector<SectionView>& bands,
                      std::uint64_t& file_entries,
                      Diagnostic& error) {
    try {
        if (m_version == 1) {
            return read_v1(bands, file_entries, error);
        }
        const bool ok = read_v2(bands, error);
        file_entries = m_log.entry_keys.size();
        return ok;
    } catch (const std::bad_alloc&) {
        error = log_error(m_path, "cannot read: out of memory");
        return false;
    }
}

bool BandReader::read_v2(const std::vector<SectionView>& bands, Diagnostic& error) {
    const PathLogInfo& info = m_log.info;
    const std::size_t width = std::size_t(info.window_width());
    const std::uint32_t key_count = std::uint32_t(m_log.keys.size());
    std::vector<std::string> raw(bands.size());
    std::vector<BandShape> shapes(bands.size());
    std::vector<std::optional<Diagnostic>> errors(bands.size());

    // Inflate every band and read its shape.
    parallel_for_each(bands.size(), m_nthreads, [&](std::size_t b) {
        Diagnostic e;
        if (!inflate_section(m_path, bands[b], raw[b], e)) {
            errors[b] = e;
        } else if (!read_band_shape_v2(raw[b], width, shapes[b])) {
            errors[b] = band_error(bands[b], "a size that does not match its rows and entries");
        }
        m_progress.add(bands[b].covered.size());
    });
    if (first_error(errors, error)) {
        return false;
    }
    // The bands must tile the window's rows in order; then every band's place is known.
    std::vector<std::uint64_t> first_entry(bands.size() + 1, 0);
    int next_row = info.y0;
    for (std::size_t b = 0; b < bands.size(); ++b) {
        if (shapes[b].y0 != next_row || shapes[b].y1 > info.y1) {
            error = continuity_error(bands[b], next_row);
            return false;
        }
        next_row = shapes[b].y1;
        first_entry[b + 1] = first_entry[b] + shapes[b].entries;
    }
    if (next_row != info.y1) {
        error = log_error(m_path, "inconsistent: the bands end at row " + std::to_string(next_row)
                                      + ", the window at row " + std::to_string(info.y1));
        return false;
    }
    const std::size_t pixels = info.window_pixels();
    const std::size_t entries = std::size_t(first_entry.back());
    m_log.alpha.resize(pixels);
    m_log.offsets.resize(pixels + 1);
    m_log.entry_keys.resize(entries);
    m_log.entry_values.resize(entries);
    m_log.offsets[pixels] = entries;

    // Decode every band into its slice, freeing its payload as soon as it is done.
    parallel_for_each(bands.size(), m_nthreads, [&](std::size_t b) {
        const std::size_t p = std::size_t(shapes[b].y0 - info.y0) * width;
        const BandSlices out{&m_log.alpha[p], &m_log.offsets[p], first_entry[b],
                             m_log.entry_keys.data() + first_entry[b],
                             m_log.entry_values.data() + first_entry[b]};
        std::string why;
        if (!decode_band_v2(raw[b], shapes[b], key_count, out, why)) {
            errors[b] = band_error(bands[b], why);
        }
        std::string().swap(raw[b]);
        m_progress.add(bands[b].covered.size());
    });
    return !first_error(errors, error);
}

bool BandReader::read_v1(const std::vector<SectionView>& bands,
                         std::uint64_t& file_entries,
                         Diagnostic& error) {
    const PathLogInfo& info = m_log.info;
    const std::size_t width = std::size_t(info.window_width());
    std::vector<DecodedBandV1> decoded(bands.size());
    std::vector<std::optional<Diagnostic>> errors(bands.size());
    parallel_for_each(bands.size(), m_nthreads, [&](std::size_t b) {
        Diagnostic e;
        std::string raw, why;
        if (!inflate_section(m_path, bands[b], raw, e)) {
            errors[b] = e;
        } else if (!decode_band_v1(raw, width, info.y1, std::uint32_t(m_log.keys.size()),
                                   decoded[b], why)) {
            errors[b] = band_error(bands[b], why);
        }
        m_progress.add(2 * bands[b].covered.size());
    });
    if (first_error(errors, error)) {
        return false;
    }
    std::size_t entries = 0;
    int next_row = info.y0;
    for (std::size_t b = 0; b < bands.size(); ++b) {
        if (decoded[b].y0 != next_row) {
            error = continuity_error(bands[b], next_row);
            return false;
        }
        next_row = decoded[b].y1;
        entries += decoded[b].keys.size();
        file_entries += decoded[b].file_entries;
    }
    if (next_row != info.y1) {
        error = log_error(m_path, "inconsistent: the bands end at row " + std::to_string(next_row)
                                      + ", the window at row " + std::to_string(info.y1));
        return false;
    }
    m_log.alpha.reserve(info.window_pixels());
    m_log.offsets.reserve(info.window_pixels() + 1);
    m_log.entry_keys.reserve(entries);
    m_log.entry_values.reserve(entries);
    m_log.offsets.push_back(0);
    for (DecodedBandV1& band : decoded) {
        m_log.alpha.insert(m_log.alpha.end(), band.alpha.begin(), band.alpha.end());
        for (std::uint32_t count : band.counts) {
            m_log.offsets.push_back(m_log.offsets.back() + count);
        }
        m_log.entry_keys.insert(m_log.entry_keys.end(), band.keys.begin(), band.keys.end());
        m_log.entry_values.insert(m_log.entry_values.end(), band.values.begin(), band.values.end());
        band = DecodedBandV1();
    }
    return true;
}

}  // namespace

Expected<PathLog> read_path_log(const std::string& path, int nthreads, const ProgressFn& progress) {
    bool readable = false;
    ProgressCounter counter(progress, 0);
    const std::string file = whole_file(path, readable, counter);
    if (!readable) {
        return log_error(path, "cannot read: " + std::string(std::strerror(errno)));
    }
    if (file.size() < 8 || std::memcmp(file.data(), kMagicPrefix, sizeof kMagicPrefix) != 0) {
        return log_error(path, "not a path log (no LPELOG signature)");
    }
    const int version = file[6] == '1' ? 1 : file[6] == '2' ? 2 : 0;
    if (version == 0) {
        return log_error(path, std::string("unsupported path log version '") + file[6] + "'",
                         {"this lpe reads versions 1 and 2"});
    }
    if (file[7] != '\n') {
        return log_error(path, "corrupt: the signature does not end in a newline");
    }
    std::size_t at = 8;
    SectionView view;
    std::string raw;
    Diagnostic error;
    // The next section, which must be `tag`, inflated into `raw`.
    auto expect = [&](const char* tag) {
        if (!find_section(path, file, version, at, view, error)) {
            return false;
        }
        if (view.tag != tag) {
            error =
                log_error(path, "corrupt: expected section '" + std::string(tag) + "' at byte "
                                    + std::to_string(view.offset) + ", found '" + view.tag + "'");
            return false;
        }
        return inflate_section(path, view, raw, error);
    };
    PathLog log;
    long long camera_kind = 0;
    if (!expect("INFO") || !parse_info(path, raw, version, log.info, camera_kind, error)
        || !expect("KIND") || !parse_kinds(path, raw, camera_kind, log.info, error)
        || !expect("KEYS") || !parse_keys(path, raw, log.info, log.keys, error)) {
        return error;
    }

    // Find the bands (headers only), then END, which must be the last bytes of the file.
    std::vector<SectionView> bands;
    for (;;) {
        if (!find_section(path, file, version, at, view, error)) {
            return error;
        }
        if (view.tag == "END ") {
            break;
        }
        if (view.tag != "TILE") {
            return log_error(path, "corrupt: unexpected section '" + view.tag + "' at byte "
                                       + std::to_string(view.offset));
        }
        bands.push_back(view);
    }
    const SectionView end_view = view;
    std::uint64_t file_entries = 0;
    if (!BandReader(path, version, nthreads, log, counter).read(bands, file_entries, error)) {
        return error;
    }
    if (!inflate_section(path, end_view, raw, error)) {
        return error;
    }
    Reader end(raw);
    std::uint64_t total = 0;
    std::uint32_t band_count = 0;
    if (!end.u64(total) || !end.u32(band_count) || !end.done() || total != file_entries
        || band_count != bands.size() || at != file.size()) {
        return log_error(
            path,
            "inconsistent: the log's totals do not match its contents (truncated or spliced?)");
    }
    counter.finish();
    return log;
}

bool is_path_log_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char magic[8] = {};
    in.read(magic, sizeof magic);
    return in && std::memcmp(magic, kMagicPrefix, sizeof kMagicPrefix) == 0
           && (magic[6] == '1' || magic[6] == '2') && magic[7] == '\n';
}

}  // namespace lpe
