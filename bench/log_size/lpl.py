"""An independent reader of the .lpl path log, version 1, written from docs/pathlog.md alone.

It shares no code with liblpe: bench/log_size/key_study.py uses it to re-key full-signature
logs, and reading every log of the sweep with it checks that the document is complete.
Standard library only.
"""

import struct
import zlib
from dataclasses import dataclass, field

MAGIC = b"LPELOG1\n"
SECTION_HEADER = struct.Struct("<4sIQQ")  # tag, flags, stored size, raw size
FLAG_ZLIB = 1


class LogError(Exception):
    """A file that is not a valid version-1 path log."""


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


def _sections(data):
    """Yields (tag, offset, raw bytes) for each section, checking sizes and checksums."""
    at = len(MAGIC)
    while at < len(data):
        if at + SECTION_HEADER.size > len(data):
            raise LogError(f"truncated section header at byte {at}")
        tag, flags, stored, raw = SECTION_HEADER.unpack_from(data, at)
        body = at + SECTION_HEADER.size
        if flags != FLAG_ZLIB or body + stored + 4 > len(data):
            raise LogError(f"section {tag!r} at byte {at}: bad flags or truncated")
        payload = zlib.decompress(data[body:body + stored])
        (crc,) = struct.unpack_from("<I", data, body + stored)
        if len(payload) != raw or zlib.crc32(payload) != crc:
            raise LogError(f"section {tag!r} at byte {at} fails its checksum")
        yield tag.decode("latin-1"), at, payload
        at = body + stored + 4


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


def read(path, with_pixels=True):
    """Reads and validates a log; pixels are left empty when with_pixels is False."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != MAGIC:
        raise LogError("not a version-1 path log")
    sections = list(_sections(data))
    tags = [s[0] for s in sections]
    if tags[:3] != ["INFO", "KIND", "KEYS"] or tags[-1] != "END " or \
            any(t != "TILE" for t in tags[3:-1]):
        raise LogError(f"unexpected section order {tags}")
    info = dict(line.split("=", 1) for line in sections[0][2].decode().splitlines() if line)
    kinds = [s.decode() for s in _strings(sections[1][2])]
    keys = [decode_key(b) for b in _strings(sections[2][2])]
    x0, y0, x1, y1 = map(int, info["window"].split(","))
    log = PathLog(info, kinds, keys, x1 - x0)
    total = 0
    next_row = y0
    for _, offset, raw in sections[3:-1]:
        band_y0, band_y1 = struct.unpack_from("<II", raw, 0)
        if band_y0 != next_row or not band_y0 < band_y1 <= y1:
            raise LogError(f"band at byte {offset} does not continue row {next_row}")
        at = 8
        for _ in range((band_y1 - band_y0) * (x1 - x0)):
            count, alpha = struct.unpack_from("<If", raw, at)
            at += 8
            if with_pixels:
                flat = struct.unpack_from("<" + "Ifff" * count, raw, at)
                log.pixels.append((alpha, [flat[i:i + 4] for i in range(0, len(flat), 4)]))
            at += 16 * count
            total += count
        if at != len(raw):
            raise LogError(f"band at byte {offset} has trailing bytes")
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
        if (len(log.keys), sum(counts), p95, counts[-1], log.kinds) != (
                info["keys"], info["entries"], info["entries_per_pixel"]["p95"],
                info["entries_per_pixel"]["max"], info["kinds"]):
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
