// The log's tables: the shot (INFO), the vertex kinds (KIND) and the keys (KEYS), written and
// checked on read.
#include "path_log_tables.h"

#include "path_log_sections.h"

#include "lpe/path_notation.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

namespace lpe::log_io {

namespace {

bool parse_int(const std::string& text, long long& out) {
    if (text.empty()) {
        return false;
    }
    char* end = nullptr;
    errno = 0;
    out = std::strtoll(text.c_str(), &end, 10);
    return errno == 0 && end == text.c_str() + text.size();
}

// The optional roulette_start field, or what its absence means in a log of this version: 3 in
// version 1 (all older than the change to 5), 5 in version 2; either clamped to max_depth + 1.
bool parse_roulette_start(const std::string& path,
                          const std::map<std::string, std::string>& fields,
                          int version,
                          PathLogInfo& info,
                          Diagnostic& error) {
    const auto start = fields.find("roulette_start");
    if (start == fields.end()) {
        info.roulette_start = roulette_start_when_unstated(version, info.max_depth);
        return true;
    }
    long long value = 0;
    if (!parse_int(start->second, value) || value < 1 || value > (long long)(info.max_depth) + 1) {
        error = log_error(path, "corrupt: the header field 'roulette_start' is '" + start->second
                                    + "', not a scattering vertex from 1 to max_depth + 1 ("
                                    + std::to_string((long long)(info.max_depth) + 1) + ")");
        return false;
    }
    info.roulette_start = int(value);
    return true;
}

}  // namespace

int roulette_start_when_unstated(int version, int max_depth) {
    return effective_roulette_start(version == 1 ? kVersion1RouletteStart : kUnstatedRouletteStart,
                                    max_depth);
}

std::string info_payload(const PathLogInfo& i, int version) {
    std::ostringstream out;
    out << "format_version=" << version << "\n"
        << "width=" << i.width << "\nheight=" << i.height << "\n"
        << "window=" << i.x0 << "," << i.y0 << "," << i.x1 << "," << i.y1 << "\n"
        << "samples=" << i.sample_begin << ":" << i.sample_end << "\n"
        << "prefix_length=" << i.prefix_length << "\nmax_depth=" << i.max_depth << "\n"
        << "seed=" << i.seed << "\nintegrator=" << i.integrator << "\n"
        << "sampler=" << i.sampler << "\n"
        << "camera_kind=" << i.camera << "\nscene=" << i.scene << "\n";
    // Only when reduced: a full-precision log's bytes are those of a log written before the
    // field existed.
    if (i.mantissa_bits < kFullMantissaBits) {
        out << "mantissa_bits=" << i.mantissa_bits << "\n";
    }
    // Only when it is not what a log without the key means (roulette_start_when_unstated), for
    // the same reason.
    if (i.roulette_start != roulette_start_when_unstated(version, i.max_depth)) {
        out << "roulette_start=" << i.roulette_start << "\n";
    }
    return out.str();
}

std::string kind_payload(const PathLogInfo& info) {
    std::string kinds;
    put_u32(kinds, std::uint32_t(info.kinds.size()));
    for (const Vertex& v : info.kinds.kinds()) {
        put_string(kinds, format_vertex(v));
    }
    return kinds;
}

std::string key_payload(const std::vector<PathKey>& keys) {
    std::string out;
    put_u32(out, std::uint32_t(keys.size()));
    std::string key_bytes;
    for (const PathKey& key : keys) {
        encode_key(key, key_bytes);
        put_string(out, key_bytes);
    }
    return out;
}

bool parse_info(const std::string& path,
                std::string_view raw,
                int version,
                PathLogInfo& info,
                long long& camera_kind,
                Diagnostic& error) {
    std::map<std::string, std::string> fields;
    std::istringstream lines{std::string(raw)};
    for (std::string line; std::getline(lines, line);) {
        const std::size_t eq = line.find('=');
        if (eq != std::string::npos) {
            fields[line.substr(0, eq)] = line.substr(eq + 1);
        }
    }
    long long v[5] = {};
    auto field_int = [&](const char* name, long long& out) {
        if (!parse_int(fields[name], out)) {
            error = log_error(path, std::string("corrupt: the header field '") + name
                                        + "' is missing or not a number");
            return false;
        }
        return true;
    };
    if (!field_int("format_version", v[0]) || !field_int("width", v[1])
        || !field_int("height", v[2]) || !field_int("prefix_length", v[3])
        || !field_int("max_depth", v[4]) || !field_int("camera_kind", camera_kind)) {
        return false;
    }
    if (v[0] != version) {
        error = log_error(path, "corrupt: format_version " + std::to_string(v[0])
                                    + " does not match the signature's version "
                                    + std::to_string(version));
        return false;
    }
    int window[4] = {0, 0, 0, 0};
    int samples[2] = {0, 0};
    if (std::sscanf(fields["window"].c_str(), "%d,%d,%d,%d", &window[0], &window[1], &window[2],
                    &window[3])
            != 4
        || std::sscanf(fields["samples"].c_str(), "%d:%d", &samples[0], &samples[1]) != 2) {
        error = log_error(path, "corrupt: the header fields 'window' or 'samples' are malformed");
        return false;
    }
    info.width = int(v[1]), info.height = int(v[2]);
    info.x0 = window[0], info.y0 = window[1], info.x1 = window[2], info.y1 = window[3];
    info.sample_begin = samples[0], info.sample_end = samples[1];
    info.prefix_length = int(v[3]);
    info.max_depth = int(v[4]);
    long long seed = 0;
    parse_int(fields["seed"], seed);
    info.seed = std::uint64_t(seed);
    info.integrator = fields["integrator"];
    // Logs written before the field existed: v1 renders all drew independent numbers, and v2
    // came after the Sobol sampler became the default.
    const auto sampler = fields.find("sampler");
    info.sampler = sampler != fields.end() ? sampler->second : v[0] == 1 ? "independent" : "sobol";
    info.scene = fields["scene"];
    // Absent in full-precision logs, and in every log written before the field existed.
    info.mantissa_bits = kFullMantissaBits;
    if (const auto bits = fields.find("mantissa_bits"); bits != fields.end()) {
        long long value = 0;
        if (!parse_int(bits->second, value) || value < kMinMantissaBits
            || value > kFullMantissaBits) {
            error = log_error(path, "corrupt: the header field 'mantissa_bits' is '" + bits->second
                                        + "', not a number from " + std::to_string(kMinMantissaBits)
                                        + " to " + std::to_string(kFullMantissaBits));
            return false;
        }
        info.mantissa_bits = int(value);
    }
    if (!parse_roulette_start(path, fields, version, info, error)) {
        return false;
    }
    if (v[1] <= 0 || v[2] <= 0 || v[1] > 65536 || v[2] > 65536 || info.x0 < 0 || info.y0 < 0
        || info.x1 > info.width || info.y1 > info.height || info.x0 >= info.x1 || info.y0 >= info.y1
        || info.sample_begin < 0 || info.sample_end <= info.sample_begin
        || info.prefix_length < 0) {
        error = log_error(path, "inconsistent header: window " + fields["window"] + ", samples "
                                    + fields["samples"] + " in a " + fields["width"] + "x"
                                    + fields["height"] + " frame");
        return false;
    }
    return true;
}

bool parse_kinds(const std::string& path,
                 std::string_view raw,
                 long long camera_kind,
                 PathLogInfo& info,
                 Diagnostic& error) {
    Reader kinds(raw);
    std::uint32_t kind_count = 0;
    if (!kinds.u32(kind_count) || kind_count > VertexKindTable::kMaxKinds) {
        error = log_error(path, "corrupt: the vertex-kind table has an impossible size");
        return false;
    }
    for (std::uint32_t k = 0; k < kind_count; ++k) {
        std::string text;
        if (!kinds.string(text)) {
            error = log_error(path, "corrupt: the vertex-kind table ends early");
            return false;
        }
        Expected<Vertex> vertex = parse_vertex(text);
        if (!vertex || info.kinds.intern(*vertex) != KindId(k)) {
            error = log_error(path, "inconsistent vertex-kind table: kind " + std::to_string(k)
                                        + " ('" + text + "') is malformed or repeated");
            return false;
        }
    }
    if (!kinds.done() || camera_kind < 0 || camera_kind >= kind_count
        || info.kinds[KindId(camera_kind)].event != EventType::Camera) {
        error = log_error(
            path, "inconsistent vertex-kind table: camera_kind does not name a camera kind");
        return false;
    }
    info.camera = KindId(camera_kind);
    return true;
}

bool parse_keys(const std::string& path,
                std::string_view raw,
                const PathLogInfo& info,
                std::vector<PathKey>& keys,
                Diagnostic& error) {
    Reader in(raw);
    std::uint32_t key_count = 0;
    if (!in.u32(key_count) || key_count > raw.size() / 12) {  // a key takes at least 12 bytes
        error = log_error(path, "corrupt: the key table has an impossible size");
        return false;
    }
    const std::size_t kind_count = info.kinds.size();
    auto scattering = [&](std::int64_t id) {
        return id >= 0 && std::size_t(id) < kind_count
               && is_scattering_event(info.kinds[KindId(id)].event);
    };
    keys.reserve(key_count);
    std::string bytes;
    for (std::uint32_t k = 0; k < key_count; ++k) {
        PathKey key;
        if (!in.string(bytes) || !decode_key(bytes, key)) {
            error = log_error(path, "corrupt: key " + std::to_string(k) + " is malformed");
            return false;
        }
        bool ok = key.emitter < kind_count && is_emitter_event(info.kinds[key.emitter].event);
        for (KindId id : key.prefix) {
            ok = ok && scattering(id);
        }
        for (KindId id : key.middle) {
            ok = ok && scattering(id);
        }
        ok = ok && (key.exact() || scattering(key.last));
        if (!ok) {
            error = log_error(path,
                              "inconsistent key table: key " + std::to_string(k)
                                  + " refers to vertex kinds that do not exist or cannot be there");
            return false;
        }
        keys.push_back(std::move(key));
    }
    if (!in.done()) {
        error = log_error(path, "corrupt: the key table has trailing bytes");
        return false;
    }
    return true;
}

}  // namespace lpe::log_io
