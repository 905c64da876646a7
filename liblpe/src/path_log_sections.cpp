// The .lpl container: encoding sections, finding them in a file and inflating them.
#include "path_log_sections.h"

#include <zlib.h>
#include <zstd.h>

#include <memory>
#include <new>

namespace lpe::log_io {

namespace {

// One compression and one decompression context per thread, kept: creating a Zstandard context
// costs more than compressing a small section.
struct ZstdContexts {
    std::unique_ptr<ZSTD_CCtx, std::size_t (*)(ZSTD_CCtx*)> compress{nullptr, ZSTD_freeCCtx};
    std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> decompress{nullptr, ZSTD_freeDCtx};
};
ZstdContexts& zstd_contexts() {
    thread_local ZstdContexts contexts;
    return contexts;
}

// A zlib stream never inflates by more than 1032:1 (deflate's longest match per two bits), so a
// raw size beyond that is a damaged header; checking it keeps a damaged size from allocating.
constexpr std::uint64_t kDeflateMaxRatio = 1032;

std::string where(const SectionView& s) {
    return "section '" + s.tag + "' at byte " + std::to_string(s.offset);
}

}  // namespace

Diagnostic log_error(const std::string& path,
                     const std::string& message,
                     std::vector<std::string> notes) {
    return Diagnostic{
        Severity::Error, ErrorKind::BadFile, path + ": " + message, {}, std::move(notes)};
}

std::uint32_t checksum(std::string_view data) {
    return std::uint32_t(crc32(0L, reinterpret_cast<const Bytef*>(data.data()), uInt(data.size())));
}

void put_u16(std::string& s, std::uint32_t v) {
    s += char(v & 0xFF), s += char((v >> 8) & 0xFF);
}
void put_u32(std::string& s, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
        s += char((v >> (8 * i)) & 0xFF);
    }
}
void put_u64(std::string& s, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
        s += char((v >> (8 * i)) & 0xFF);
    }
}
void put_string(std::string& s, const std::string& text) {
    put_u16(s, std::uint32_t(text.size()));
    s += text;
}

bool Reader::take(int bytes, std::uint32_t& v) {
    if (m_at + std::size_t(bytes) > m_data.size()) {
        return false;
    }
    v = 0;
    for (int i = bytes - 1; i >= 0; --i) {
        v = (v << 8) | std::uint8_t(m_data[m_at + std::size_t(i)]);
    }
    m_at += std::size_t(bytes);
    return true;
}
bool Reader::u64(std::uint64_t& v) {
    std::uint32_t low = 0, high = 0;
    if (m_at + 8 > m_data.size()) {
        return false;
    }
    take(4, low), take(4, high);
    v = (std::uint64_t(high) << 32) | low;
    return true;
}
bool Reader::f32(float& f) {
    std::uint32_t v = 0;
    if (!u32(v)) {
        return false;
    }
    std::memcpy(&f, &v, 4);
    return true;
}
bool Reader::string(std::string& out) {
    std::uint32_t n = 0;
    if (!u16(n) || m_at + n > m_data.size()) {
        return false;
    }
    out.assign(m_data.substr(m_at, n));
    m_at += n;
    return true;
}

std::string encode_section(const char tag[4], std::string_view raw, Codec codec, int zstd_level) {
    std::string out;
    encode_section(tag, raw, codec, zstd_level, out);
    return out;
}

void encode_section(
    const char tag[4], std::string_view raw, Codec codec, int zstd_level, std::string& out) {
    std::size_t bound = 0;
    if (codec == Codec::Zlib) {
        bound = compressBound(uLong(raw.size()));
    } else {
        bound = ZSTD_compressBound(raw.size());
    }
    // Every byte up to the stream's end is written below; resize() keeps the storage.
    out.resize(kSectionHeader + bound + 8);
    char* stream = out.data() + kSectionHeader;
    std::size_t stored = bound;
    if (codec == Codec::Zlib) {
        uLongf size = uLongf(bound);
        if (compress2(reinterpret_cast<Bytef*>(stream), &size,
                      reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()), 6)
            != Z_OK) {
            throw std::bad_alloc();
        }
        stored = size;
    } else {
        ZstdContexts& contexts = zstd_contexts();
        if (!contexts.compress) {
            contexts.compress.reset(ZSTD_createCCtx());
        }
        // ZSTD_compressCCtx records the content size in the frame header, which the reader checks
        // against the section's raw size before it allocates.
        stored = contexts.compress ? ZSTD_compressCCtx(contexts.compress.get(), stream, bound,
                                                       raw.data(), raw.size(), zstd_level)
                                   : std::size_t(-1);
        if (ZSTD_isError(stored)) {
            throw std::bad_alloc();  // the bound always suffices: only memory can fail
        }
    }
    std::string header(tag, 4);
    put_u32(header, std::uint32_t(codec));
    put_u64(header, stored);
    put_u64(header, raw.size());
    out.replace(0, kSectionHeader, header);
    out.resize(kSectionHeader + stored);
    const std::uint32_t stored_crc = checksum(out);
    put_u32(out, checksum(raw));
    put_u32(out, stored_crc);
}

bool find_section(const std::string& path,
                  std::string_view file,
                  int version,
                  std::size_t& at,
                  SectionView& s,
                  Diagnostic& error) {
    s.offset = at;
    if (at + kSectionHeader > file.size()) {
        error = log_error(path, "truncated: a section header at byte " + std::to_string(at)
                                    + " needs " + std::to_string(kSectionHeader) + " bytes, "
                                    + std::to_string(file.size() - at) + " remain");
        return false;
    }
    s.tag.assign(file.substr(at, 4));
    Reader header(file.substr(at + 4, kSectionHeader - 4));
    std::uint32_t flags = 0;
    std::uint64_t stored = 0;
    header.u32(flags);
    header.u64(stored);
    header.u64(s.raw_size);
    at += kSectionHeader;
    const std::size_t trailer = version == 1 ? 4 : 8;
    if (stored > file.size() - at || file.size() - at - stored < trailer) {
        error = log_error(path, "truncated: " + where(s) + " claims " + std::to_string(stored)
                                    + " bytes, " + std::to_string(file.size() - at) + " remain");
        return false;
    }
    const bool known_codec = flags == std::uint32_t(Codec::Zlib)
                             || (version >= 2 && flags == std::uint32_t(Codec::Zstd));
    if (!known_codec || s.raw_size > kMaxRawSize
        || (flags == std::uint32_t(Codec::Zlib) && s.raw_size > kDeflateMaxRatio * stored + 64)) {
        error = log_error(path, "corrupt: " + where(s) + " has an impossible header");
        return false;
    }
    s.codec = Codec(flags);
    s.stored = file.substr(at, std::size_t(stored));
    at += std::size_t(stored);
    Reader tail(file.substr(at, trailer));
    tail.u32(s.crc);
    s.covered = file.substr(s.offset, kSectionHeader + std::size_t(stored));
    s.covered_crc = 0;
    if (version >= 2) {
        tail.u32(s.covered_crc);
    }
    s.version = version;
    at += trailer;
    return true;
}

bool inflate_section(const std::string& path,
                     const SectionView& s,
                     std::string& raw,
                     Diagnostic& error) {
    auto corrupt = [&] {
        error = log_error(path, "corrupt: " + where(s) + " fails its checksum");
        return false;
    };
    // Version 2 checksums the stored bytes too: a codec may ignore some bits of its stream
    // (Zstandard's frame header has an unused one), and a flipped bit must never go unseen.
    if (s.version >= 2 && checksum(s.covered) != s.covered_crc) {
        return corrupt();
    }
    if (s.codec == Codec::Zstd) {
        // The frame states its content size; a mismatch with the header is damage, found before
        // anything is allocated.
        if (ZSTD_getFrameContentSize(s.stored.data(), s.stored.size()) != s.raw_size) {
            return corrupt();
        }
    }
    try {
        raw.assign(std::size_t(s.raw_size), '\0');
    } catch (const std::bad_alloc&) {
        error = log_error(path, "cannot read: " + where(s) + " needs " + std::to_string(s.raw_size)
                                    + " bytes of memory");
        return false;
    }
    std::size_t size = 0;
    if (s.codec == Codec::Zlib) {
        uLongf inflated = uLongf(s.raw_size);
        if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &inflated,
                       reinterpret_cast<const Bytef*>(s.stored.data()), uLong(s.stored.size()))
            != Z_OK) {
            return corrupt();
        }
        size = inflated;
    } else {
        ZstdContexts& contexts = zstd_contexts();
        if (!contexts.decompress) {
            contexts.decompress.reset(ZSTD_createDCtx());
        }
        size = contexts.decompress
                   ? ZSTD_decompressDCtx(contexts.decompress.get(), raw.data(), raw.size(),
                                         s.stored.data(), s.stored.size())
                   : std::size_t(-1);
        if (ZSTD_isError(size)) {
            return corrupt();
        }
    }
    if (size != s.raw_size || checksum(raw) != s.crc) {
        return corrupt();
    }
    return true;
}

}  // namespace lpe::log_io
