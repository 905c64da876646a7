// The .lpl container (docs/pathlog.md 3.3): sections with a tag, a codec, sizes, a compressed
// stream and CRC-32s of the raw payload and (version 2) of the stored bytes, plus the
// little-endian helpers both versions use.
// Private to liblpe.
#pragma once

#include "lpe/diagnostic.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace lpe::log_io {

/// How a section's payload is stored (the header's flags word).
enum class Codec : std::uint32_t {
    Zlib = 1,  ///< an RFC 1950 zlib stream: the only codec of version 1
    Zstd = 2,  ///< one Zstandard frame (RFC 8878): what version 2 writes
};

/// tag, flags, stored size, raw size.
constexpr std::size_t kSectionHeader = 4 + 4 + 8 + 8;
/// No section's payload may inflate to more than this (a damaged size cannot allocate more).
constexpr std::uint64_t kMaxRawSize = std::uint64_t(1) << 36;

Diagnostic log_error(const std::string& path,
                     const std::string& message,
                     std::vector<std::string> notes = {});

/// A whole version-2 section: header, the compressed payload, the CRC-32 of `raw` and the CRC-32
/// of the header and the payload. Zstd sections are compressed at `zstd_level`; the bytes
/// depend only on `raw`, the codec and the level.
/// Throws std::bad_alloc when memory runs out.
std::string encode_section(const char tag[4],
                           std::string_view raw,
                           Codec codec,
                           int zstd_level = 1);
/// The same into `out`, whose storage is reused (a writer compressing band after band).
void encode_section(
    const char tag[4], std::string_view raw, Codec codec, int zstd_level, std::string& out);

/// A section found in the file, not yet inflated.
struct SectionView {
    std::string tag;
    std::size_t offset = 0;  ///< of the section header in the file
    Codec codec = Codec::Zlib;
    std::string_view stored;  ///< the compressed payload
    std::uint64_t raw_size = 0;
    std::uint32_t crc = 0;          ///< of the raw payload
    std::string_view covered;       ///< the header and the stream
    std::uint32_t covered_crc = 0;  ///< of `covered` (version 2)
    int version = 2;
};

/// Reads the header of the section at `at` and moves `at` past it, checking every length against
/// the file and the codec against those `version` allows. False with `error` set otherwise.
bool find_section(const std::string& path,
                  std::string_view file,
                  int version,
                  std::size_t& at,
                  SectionView& section,
                  Diagnostic& error);

/// Inflates a section into `raw` and checks its size and CRC. Thread-safe.
bool inflate_section(const std::string& path,
                     const SectionView& section,
                     std::string& raw,
                     Diagnostic& error);

/// CRC-32 (ISO-HDLC, as zlib's crc32).
std::uint32_t checksum(std::string_view data);

// Little-endian appends, for the small tables.
void put_u16(std::string& s, std::uint32_t v);
void put_u32(std::string& s, std::uint32_t v);
void put_u64(std::string& s, std::uint64_t v);
void put_string(std::string& s, const std::string& text);

// Little-endian stores into presized buffers, for the bands. Return the position after.
inline char* store_u32(char* out, std::uint32_t v) {
    out[0] = char(v & 0xFF), out[1] = char((v >> 8) & 0xFF);
    out[2] = char((v >> 16) & 0xFF), out[3] = char((v >> 24) & 0xFF);
    return out + 4;
}
inline char* store_f32(char* out, float f) {
    std::uint32_t v = 0;
    std::memcpy(&v, &f, 4);
    return store_u32(out, v);
}

/// A bounds-checked little-endian reader over one payload.
class Reader {
public:
    explicit Reader(std::string_view data) : m_data(data) {}
    bool u16(std::uint32_t& v) { return take(2, v); }
    bool u32(std::uint32_t& v) { return take(4, v); }
    bool u64(std::uint64_t& v);
    bool f32(float& f);
    bool string(std::string& out);
    bool done() const { return m_at == m_data.size(); }
    std::size_t position() const { return m_at; }

private:
    bool take(int bytes, std::uint32_t& v);
    std::string_view m_data;
    std::size_t m_at = 0;
};

}  // namespace lpe::log_io
