"""An independent reader of the .lpl path log, versions 1 and 2, written from docs/pathlog.md alone.

It shares no code with liblpe: bench/log_size/key_study.py uses it to re-key full-signature
logs, and reading every log of the sweep with it checks that the document is complete.
Standard library only, plus the `zstd` command-line tool (Debian package `zstd`) for version 2,
whose sections are Zstandard frames: Python's standard library reads no Zstandard before 3.14.
"""

import struct
import subprocess
import zlib
from dataclasses import dataclass, field

MAGICS = {b"LPELOG1\n": 1, b"LPELOG2\n": 2}
SECTION_HEADER = struct.Struct("<4sIQQ")  # tag, flags, stored size, raw size
FLAG_ZLIB = 1
FLAG_ZSTD = 2


class LogError(Exception):
    """A file that is not a valid path log."""


@dataclass(frozen=True)
class Key:
    """A path key: exact when last is None (prefix is then the whole signature)."""

    prefix: tuple
    middle: tuple = ()
    middle_length: int = 0
    last: int = None
    emitter: int = 0

    def exact(self):
        return self.last is None


@dataclass
class PathLog:
    info: dict
    kinds: list
    keys: list
    width: int = 0
    pixels: list = field(default_factory=list)  # per window pixel: (alpha, [(key, r, g, b)])
    mantissa_bits: int = 23  # INFO's mantissa_bits: the values' precision (docs/pathlog.md 3.13)
    roulette_start: int = 5  # INFO's roulette_start (docs/pathlog.md 3.4)


def _unzstd(frames):
    """Inflates Zstandard frames with one run of the zstd tool: its output is the frames'
    contents one after the other, which the raw sizes of the section headers split again."""
    if not frames:
        return []
    out = subprocess.run(["zstd", "-d", "-c", "-q"], input=b"".join(f for f, _ in frames),
                         capture_output=True, check=False)
    if out.returncode != 0 or len(out.stdout) != sum(raw for _, raw in frames):
        raise LogError("a Zstandard section does not inflate to its raw size")
    parts, at = [], 0
    for _, raw in frames:
        parts.append(out.stdout[at:at + raw])
        at += raw
    return parts


def trailer_size(version):
    """Bytes after a section's stream: the CRC of the raw payload, and in version 2 the CRC of
    the section's header and stream."""
    return 4 if version == 1 else 8


def _sections(data, version):
    """The sections as (tag, offset, raw bytes), checking sizes and checksums."""
    at = 8
    found = []  # (tag, offset, flags, stored bytes, raw size, crc)
    trailer = trailer_size(version)
    while at < len(data):
        if at + SECTION_HEADER.size > len(data):
            raise LogError(f"truncated section header at byte {at}")
        tag, flags, stored, raw = SECTION_HEADER.unpack_from(data, at)
        body = at + SECTION_HEADER.size
        allowed = (FLAG_ZLIB,) if version == 1 else (FLAG_ZLIB, FLAG_ZSTD)
        if flags not in allowed or body + stored + trailer > len(data):
            raise LogError(f"section {tag!r} at byte {at}: bad flags or truncated")
        (crc,) = struct.unpack_from("<I", data, body + stored)
        if version >= 2:
            (stored_crc,) = struct.unpack_from("<I", data, body + stored + 4)
            if zlib.crc32(data[at:body + stored]) != stored_crc:
                raise LogError(f"section {tag!r} at byte {at} fails its checksum")
        found.append((tag.decode("latin-1"), at, flags, data[body:body + stored], raw, crc))
        at = body + stored + trailer
    zstd = iter(_unzstd([(s[3], s[4]) for s in found if s[2] == FLAG_ZSTD]))
    out = []
    for tag, offset, flags, stored, raw, crc in found:
        payload = zlib.decompress(stored) if flags == FLAG_ZLIB else next(zstd)
        if len(payload) != raw or zlib.crc32(payload) != crc:
            raise LogError(f"section {tag!r} at byte {offset} fails its checksum")
        out.append((tag, offset, payload))
    return out


def _strings(raw):
    """A u32 count, then that many u16-length-prefixed byte strings."""
    (count,) = struct.unpack_from("<I", raw, 0)
    at, out = 4, []
    for _ in range(count):
        (n,) = struct.unpack_from("<H", raw, at)
        out.append(raw[at + 2:at + 2 + n])
        at += 2 + n
    if at != len(raw):
        raise LogError("trailing bytes after a table")
    return out


def decode_key(b):
    """The key encoding: u16 fields, little-endian (docs/pathlog.md, "KEYS")."""
    words = struct.unpack(f"<{len(b) // 2}H", b)
    n = words[0]
    prefix = words[1:1 + n]
    m = words[1 + n]
    middle = words[2 + n:2 + n + m]
    length, last_plus_one, emitter = words[2 + n + m:5 + n + m]
    if len(words) != 5 + n + m:
        raise LogError("malformed key")
    return Key(tuple(prefix), tuple(middle), length,
               None if last_plus_one == 0 else last_plus_one - 1, emitter)


def _band_v1(raw, pixels, with_pixels, log):
    """Per pixel count and alpha, then per entry key, R, G, B; returns the entries."""
    at, total = 8, 0
    for _ in range(pixels):
        count, alpha = struct.unpack_from("<If", raw, at)
        at += 8
        if with_pixels:
            flat = struct.unpack_from("<" + "Ifff" * count, raw, at)
            log.pixels.append((alpha, [flat[i:i + 4] for i in range(0, len(flat), 4)]))
        at += 16 * count
        total += count
    if at != len(raw):
        raise LogError("a band has trailing bytes")
    return total


def _planes(raw, at, n, fmt):
    """n 4-byte words stored as 4 byte planes from `at`, as a tuple of format `fmt` (I or f)."""
    planes = [raw[at + b * n:at + (b + 1) * n] for b in range(4)]
    words = bytearray(4 * n)
    for b in range(4):
        words[b::4] = planes[b]
    return struct.unpack(f"<{n}{fmt}", words)


def _band_v2(raw, pixels, with_pixels, log):
    """Planar: counts, alphas, key gaps, then R, G ^ R, B ^ R as one array of 3E words, each
    array as 4 byte planes; returns the entries."""
    (entries,) = struct.unpack_from("<Q", raw, 8)
    if len(raw) != 16 + 8 * pixels + 16 * entries:
        raise LogError("a band's size does not match its rows and entries")
    counts = _planes(raw, 16, pixels, "I")
    if sum(counts) != entries:
        raise LogError("a band's pixel counts do not add up to its entries")
    if with_pixels:
        alphas = _planes(raw, 16 + 4 * pixels, pixels, "f")
        at = 16 + 8 * pixels
        gaps = _planes(raw, at, entries, "I")
        rgb = _planes(raw, at + 4 * entries, 3 * entries, "I")
        as_float = struct.Struct("<f")

        def f32(bits):
            return as_float.unpack(struct.pack("<I", bits))[0]

        # A reduced log's normal values have their low 23 - mantissa_bits bits zero; lpe's
        # reader trusts that (the CRCs catch damage), this one checks it.
        low = (1 << (23 - log.mantissa_bits)) - 1
        e = 0
        for count, alpha in zip(counts, alphas):
            entries_of_pixel, key = [], 0
            for _ in range(count):
                key += gaps[e]
                r = rgb[e]
                g, b = rgb[entries + e] ^ r, rgb[2 * entries + e] ^ r
                if low and any(w & low and w & 0x7F800000 for w in (r, g, b)):
                    raise LogError(f"a value has more than {log.mantissa_bits} mantissa bits")
                entries_of_pixel.append((key, f32(r), f32(g), f32(b)))
                key += 1
                e += 1
            log.pixels.append((alpha, entries_of_pixel))
    return entries


def read(path, with_pixels=True):
    """Reads and validates a log; pixels are left empty when with_pixels is False."""
    with open(path, "rb") as f:
        data = f.read()
    version = MAGICS.get(data[:8])
    if version is None:
        raise LogError("not a version-1 or version-2 path log")
    sections = _sections(data, version)
    tags = [s[0] for s in sections]
    if tags[:3] != ["INFO", "KIND", "KEYS"] or tags[-1] != "END " or \
            any(t != "TILE" for t in tags[3:-1]):
        raise LogError(f"unexpected section order {tags}")
    info = dict(line.split("=", 1) for line in sections[0][2].decode().splitlines() if line)
    if info.get("format_version") != str(version):
        raise LogError("format_version does not match the signature")
    kinds = [s.decode() for s in _strings(sections[1][2])]
    keys = [decode_key(b) for b in _strings(sections[2][2])]
    x0, y0, x1, y1 = map(int, info["window"].split(","))
    log = PathLog(info, kinds, keys, x1 - x0, mantissa_bits=int(info.get("mantissa_bits", "23")))
    if not 1 <= log.mantissa_bits <= 23:
        raise LogError(f"mantissa_bits {log.mantissa_bits} is not from 1 to 23")
    # Absent: 3 in version 1 (every such log predates roulette from vertex 5), 5 in version 2;
    # a start past the deepest vertex (no roulette) is stated as max_depth + 1.
    depth = int(info["max_depth"])
    log.roulette_start = int(info.get("roulette_start", min(3 if version == 1 else 5, depth + 1)))
    if not 1 <= log.roulette_start <= depth + 1:
        raise LogError(f"roulette_start {log.roulette_start} is not from 1 to max_depth + 1")
    total = 0
    next_row = y0
    band = _band_v1 if version == 1 else _band_v2
    for _, offset, raw in sections[3:-1]:
        band_y0, band_y1 = struct.unpack_from("<II", raw, 0)
        if band_y0 != next_row or not band_y0 < band_y1 <= y1:
            raise LogError(f"band at byte {offset} does not continue row {next_row}")
        total += band(raw, (band_y1 - band_y0) * (x1 - x0), with_pixels, log)
        next_row = band_y1
    entries, bands = struct.unpack("<QI", sections[-1][2])
    if next_row != y1 or entries != total or bands != len(sections) - 4:
        raise LogError("the END totals do not match the contents")
    return log


def _check_against_lpe_comp(comp, paths):
    """Reads each log here and with `lpe-comp --json info`; returns the paths that disagree."""
    import json
    import subprocess

    disagree = []
    for path in paths:
        log = read(path)
        info = json.loads(subprocess.run([comp, "--json", "info", path], capture_output=True,
                                         text=True, check=True).stdout)
        counts = sorted(len(entries) for _, entries in log.pixels)
        p95 = counts[min(len(counts) - 1, len(counts) * 95 // 100)]
        if (len(log.keys), sum(counts), p95, counts[-1], log.kinds, log.mantissa_bits,
                log.roulette_start) != (
                info["keys"], info["entries"], info["entries_per_pixel"]["p95"],
                info["entries_per_pixel"]["max"], info["kinds"], info["mantissa_bits"],
                info["roulette_start"]):
            disagree.append(path)
    return disagree


if __name__ == "__main__":
    import sys

    if len(sys.argv) < 3:
        sys.exit("usage: lpl.py LPE-COMP LOG.lpl...  (checks this reader against lpe-comp info)")
    wrong = _check_against_lpe_comp(sys.argv[1], sys.argv[2:])
    print(f"lpl.py: {len(sys.argv) - 2 - len(wrong)} of {len(sys.argv) - 2} logs read the same "
          "as lpe-comp info" + (": differ: " + " ".join(wrong) if wrong else ""))
    sys.exit(1 if wrong else 0)
