#!/usr/bin/env python3
"""Would predicting G and B from R, per key, shrink the path log enough to matter?

Format version 2 stores an entry's sums as the bits of R, G ^ R and B ^ R, one array of 3E words
in byte planes, Zstandard level 1 (docs/pathlog.md 3.7, 3.12). The XOR removes grey paths (G = R)
and the top bits where G and R are within a factor of two; the rest of G and B is mantissa noise.
But on a key whose vertices have constant colours and whose emitter has one colour, every
sample's contribution has the same G/R and B/R (the products of the albedos and the emission), so
a key's summed G is ratio_k × summed R up to float rounding. This script measures, as a
simulation of a hypothetical format v3 (the files are not changed), what the value planes
would take after Zstandard level 1 if G and B were stored as residuals from the prediction
P = f32(ratio_k × R) (rounded to the log's mantissa bits in a reduced log):

  plain           G and B as they are (no XOR): what the XOR already saves
  xor R           today's format: G ^ R (the prediction with ratio 1)
  diff R          the integer difference of the bits, G - R, zigzag-coded (small of either sign;
                  in a reduced log in steps of its precision, so its zero planes stay zero)
  last xor/diff   ratio_k = f32(G / R) of the key's previous entry in file order (the pixel
                  before that had the key); a key's first entry, or one after an entry with
                  R = 0, predicts with ratio 1
  running x/d     ratio_k = f32(sum G / sum R) over all of the key's previous entries (float64
                  sums, added in file order)
  band-local      'last', learnt only within a band (each band decodes on its own, as v2's
                  bands do, docs/pathlog.md 3.10)
  table xor/diff  ratio_k = f32(sum G / sum R) over the whole log, stored once per key (two f32
                  per key in byte planes, one more Zstandard frame, counted in the bytes)
  bound           G and B cost nothing (not a coding): what any prediction could reach

Per log it prints the bytes per entry of the value planes (each band's 3E words compressed on
their own, and each channel alone), the share of zero residuals, and the whole file's bytes per
pixel (the tables as stored, each band's payload compressed as lpe would); and the share of
entries whose key has one G/R over the log, where the idea's premise holds.

Every variant is checked lossless: a decoder that sees only R, the keys, the residuals and (for
'table') the stored ratios rebuilds G and B, and they must equal the log's bits exactly. The
figures are reproduced first: the bands re-encoded in today's layout must be the file's raw
payloads byte for byte, and compressed with the system's libzstd (the library lpe links, through
ctypes) at level 1 the file's stored frames, so every other figure is what lpe would write.

Reads logs with lpl.py (the independent reader, which also checks every CRC). Needs numpy (a
venv: python3 -m venv results/venv && results/venv/bin/pip install numpy), libzstd.so.1 (Debian
libzstd1, a dependency of libzstd-dev, which scripts/setup.sh installs) and the zstd tool
(lpl.py). Version-2 logs only (`lpe-comp merge OLD.lpl -o NEW.lpl` rewrites a v1 log in v2).

    results/venv/bin/python bench/log_size/channel_study.py LOG.lpl... [--csv OUT.csv]
"""

import argparse
import csv
import ctypes
import struct
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lpl  # noqa: E402

SECTION = struct.Struct("<4sIQQ")
SECTION_OVERHEAD = SECTION.size + 8  # header and the two CRCs of a version-2 section


class Zstd:
    """Level-1 Zstandard through the system's libzstd, as lpe's writer calls it."""

    def __init__(self):
        self.lib = ctypes.CDLL("libzstd.so.1")
        self.lib.ZSTD_compressBound.restype = ctypes.c_size_t
        self.lib.ZSTD_compressBound.argtypes = [ctypes.c_size_t]
        self.lib.ZSTD_compress.restype = ctypes.c_size_t
        self.lib.ZSTD_compress.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_char_p,
                                           ctypes.c_size_t, ctypes.c_int]
        self.lib.ZSTD_decompress.restype = ctypes.c_size_t
        self.lib.ZSTD_decompress.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_char_p,
                                             ctypes.c_size_t]
        self.lib.ZSTD_isError.argtypes = [ctypes.c_size_t]
        self.lib.ZSTD_versionString.restype = ctypes.c_char_p
        self.version = self.lib.ZSTD_versionString().decode()

    def compress(self, data):
        out = ctypes.create_string_buffer(self.lib.ZSTD_compressBound(len(data)))
        n = self.lib.ZSTD_compress(out, len(out), data, len(data), 1)
        if self.lib.ZSTD_isError(n):
            raise RuntimeError("ZSTD_compress failed")
        return out.raw[:n]

    def decompress(self, frame, raw_size):
        out = ctypes.create_string_buffer(max(raw_size, 1))
        n = self.lib.ZSTD_decompress(out, raw_size, frame, len(frame))
        if self.lib.ZSTD_isError(n) or n != raw_size:
            raise RuntimeError("ZSTD_decompress failed")
        return out.raw[:n]


def stored_sections(data):
    """(tag, compressed stream, raw size) of each section of a version-2 file."""
    at, out = 8, []
    while at < len(data):
        tag, codec, stored, raw = SECTION.unpack_from(data, at)
        if codec != lpl.FLAG_ZSTD:
            raise SystemExit("channel_study: a section is not Zstandard (not written by lpe?)")
        out.append((tag.decode("latin-1"), data[at + SECTION.size:at + SECTION.size + stored], raw))
        at += SECTION.size + stored + 8
    return out


def planes(words):
    """The byte planes of an array of u32 words (docs/pathlog.md 3.1)."""
    return np.ascontiguousarray(words.astype("<u4").view(np.uint8).reshape(-1, 4).T).tobytes()


def as_f32(bits):
    return bits.view(np.float32)


def round_bits(bits, mantissa_bits):
    """Rounds float bit patterns to `mantissa_bits`, nearest, ties to even; a carry into the
    infinities keeps the truncation. Only a predictor: encoder and decoder use this same
    function, so it need not be lpe's round_to_mantissa_bits."""
    drop = 23 - mantissa_bits
    if drop == 0:
        return bits
    half = np.uint32((1 << (drop - 1)) - 1)
    keep = ~np.uint32((1 << drop) - 1)
    rounded = (bits + half + ((bits >> np.uint32(drop)) & np.uint32(1))) & keep
    truncated = bits & keep
    overflow = (rounded & np.uint32(0x7F800000)) == np.uint32(0x7F800000)
    return np.where(overflow, truncated, rounded)


def predict(ratio, r_bits, valid, mantissa_bits):
    """The bits of f32(ratio × R), rounded as the log's values are; R itself where the ratio is
    not usable."""
    with np.errstate(all="ignore"):
        p = (ratio.astype(np.float32) * as_f32(r_bits)).view(np.uint32)
    return np.where(valid, round_bits(p, mantissa_bits), r_bits)


def usable(ratio):
    return np.isfinite(ratio) & (ratio > 0)


# Residuals: r(x, p) and its inverse x(r, p), on u32 bit patterns (numpy wraps modulo 2^32).
def xor_residual(x, p):
    return x ^ p


def xor_inverse(res, p):
    return res ^ p


def diff_residual(x, p, drop=0):
    """x - p zigzag-coded (small of either sign), in steps of the log's precision: the
    difference's low `drop` bits (zero between two rounded values, not always on subnormals) are
    kept as they are below the zigzag, so that the planes of zeros stay zeros."""
    d = (x - p).view(np.int32)
    high = d >> np.int32(drop)
    zigzag = ((high << np.int32(1)) ^ (high >> np.int32(31))).view(np.uint32)
    return (zigzag << np.uint32(drop)) | (d.view(np.uint32) & np.uint32((1 << drop) - 1))


def diff_inverse(res, p, drop=0):
    zigzag = res >> np.uint32(drop)
    high = (zigzag >> np.uint32(1)) ^ (np.uint32(0) - (zigzag & np.uint32(1)))
    return p + ((high << np.uint32(drop)) | (res & np.uint32((1 << drop) - 1)))


RESIDUALS = {"xor": (xor_residual, xor_inverse), "diff": (diff_residual, diff_inverse)}


def residual_pair(kind, mantissa_bits):
    """The residual and its inverse for a log of `mantissa_bits`."""
    forward, inverse = RESIDUALS[kind]
    if kind == "xor":
        return forward, inverse
    drop = 23 - mantissa_bits
    return (lambda x, p: forward(x, p, drop)), (lambda res, p: inverse(res, p, drop))


class Groups:
    """Entries grouped by key (or by key and band), each group in file order."""

    def __init__(self, keys, bands=None):
        n = len(keys)
        gid = keys.astype(np.int64) if bands is None else bands.astype(np.int64) * (
            int(keys.max()) + 1) + keys
        _, self.gid = np.unique(gid, return_inverse=True)
        self.count = int(self.gid.max()) + 1 if n else 0
        order = np.lexsort((np.arange(n), self.gid))
        sorted_gid = self.gid[order]
        first = np.ones(n, bool)
        first[1:] = sorted_gid[1:] != sorted_gid[:-1]
        start = np.maximum.accumulate(np.where(first, np.arange(n), 0))
        rank = np.empty(n, np.int64)
        rank[order] = np.arange(n) - start
        self.prev = np.full(n, -1, np.int64)
        self.prev[order[~first]] = order[np.flatnonzero(~first) - 1]
        by_rank = np.argsort(rank, kind="stable")
        self.ranks = np.split(by_rank, np.cumsum(np.bincount(rank))[:-1])


def learnt(groups, r_bits, known, residual, mantissa_bits, ratio_of):
    """Encodes (known = the channel's bits) or decodes (known = None, residual given) a channel
    whose ratio is learnt from the key's earlier entries, rank by rank: an entry's prediction
    needs only entries of lower rank in its group, decoded before it."""
    forward, inverse = residual_pair(residual[0], mantissa_bits)
    decoding = known is None
    x = np.zeros_like(r_bits) if decoding else known
    out = np.empty_like(r_bits)
    sum_x = np.zeros(groups.count)
    sum_r = np.zeros(groups.count)
    r = as_f32(r_bits).astype(np.float64)
    for rank, idx in enumerate(groups.ranks):
        if rank == 0:
            p = r_bits[idx]
        else:
            with np.errstate(all="ignore"):
                if ratio_of == "last":
                    prev = groups.prev[idx]
                    ratio = as_f32(x[prev]) / as_f32(r_bits[prev])
                else:
                    g = groups.gid[idx]
                    ratio = (sum_x[g] / sum_r[g]).astype(np.float32)
            p = predict(ratio, r_bits[idx], usable(ratio), mantissa_bits)
        if decoding:
            x[idx] = inverse(residual[1][idx], p)
        else:
            out[idx] = forward(x[idx], p)
        if ratio_of == "running":
            sum_x[groups.gid[idx]] += as_f32(x[idx])
            sum_r[groups.gid[idx]] += r[idx]
    return x if decoding else out


def table_ratios(keys, key_count, r_bits, x_bits):
    """Per key f32(sum X / sum R) over the whole log; 1 where that is not usable."""
    sum_x = np.bincount(keys, weights=as_f32(x_bits).astype(np.float64), minlength=key_count)
    sum_r = np.bincount(keys, weights=as_f32(r_bits).astype(np.float64), minlength=key_count)
    with np.errstate(all="ignore"):
        ratio = (sum_x / sum_r).astype(np.float32)
    return np.where(usable(ratio), ratio, np.float32(1))


def tabled(keys, r_bits, ratios, known, residual, mantissa_bits):
    forward, inverse = residual_pair(residual[0], mantissa_bits)
    p = predict(ratios[keys], r_bits, usable(ratios[keys]), mantissa_bits)
    return inverse(residual[1], p) if known is None else forward(known, p)


class Log:
    """A version-2 log as arrays, with its stored sections."""

    def __init__(self, path, zstd):
        data = Path(path).read_bytes()
        if data[:8] != b"LPELOG2\n":
            raise SystemExit(f"channel_study: {path} is not a version-2 log "
                             "(lpe-comp merge OLD.lpl -o NEW.lpl rewrites it)")
        self.path, self.file_bytes = str(path), len(data)
        self.sections = stored_sections(data)
        log = lpl.read(path)
        self.mantissa_bits = log.mantissa_bits
        self.key_count = len(log.keys)
        self.pixels = len(log.pixels)
        self.counts = np.array([len(e) for _, e in log.pixels], np.uint32)
        self.alpha_bits = np.array([a for a, _ in log.pixels], np.float32).view(np.uint32)
        flat = [entry for _, entries in log.pixels for entry in entries]
        self.keys = np.array([e[0] for e in flat], np.int64)
        rgb = np.array([e[1:] for e in flat], np.float64).astype(np.float32)
        self.r, self.g, self.b = (np.ascontiguousarray(rgb[:, c]).view(np.uint32) for c in range(3))
        self.entries = len(flat)
        # Bands as the file has them: rows from each TILE's first 8 bytes.
        width = log.width
        self.bands = []  # (y0, y1, first pixel, end pixel, first entry, end entry, section index)
        offsets = np.concatenate([[0], np.cumsum(self.counts, dtype=np.int64)])
        y_first, pixel = int(log.info["window"].split(",")[1]), 0
        for i, (tag, stream, raw) in enumerate(self.sections):
            if tag == "TILE":
                y0, y1 = struct.unpack("<II", zstd.decompress(stream, raw)[:8])
                end = pixel + (y1 - y0) * width
                self.bands.append((y0, y1, pixel, end, int(offsets[pixel]), int(offsets[end]), i))
                pixel = end
        assert self.bands[0][0] == y_first and pixel == self.pixels
        self.band_of_entry = np.repeat(np.arange(len(self.bands)),
                                       [b[5] - b[4] for b in self.bands])
        self.table_bytes = sum(SECTION_OVERHEAD + len(stream)
                               for tag, stream, _ in self.sections if tag != "TILE")

    def band_payload(self, band, values):
        """A band's raw payload in the v2 layout with the given 3E value words."""
        y0, y1, p0, p1, e0, e1, _ = band
        counts = self.counts[p0:p1]
        keys = self.keys[e0:e1]
        # A pixel's first entry stores its key, each next one the gap to the previous minus one.
        head = np.cumsum(np.concatenate([[0], counts[:-1]]), dtype=np.int64)[counts > 0]
        gaps = keys - np.concatenate([[0], keys[:-1]]) - 1
        gaps[head] = keys[head]
        header = struct.pack("<IIQ", y0, y1, e1 - e0)
        return b"".join([header, planes(counts), planes(self.alpha_bits[p0:p1]),
                         planes(gaps.astype(np.uint32)), planes(values)])


def measure(log, zstd, variants):
    """Rows of bytes per variant; every variant decoded back and compared."""
    rows = []
    for name, encode, decode, extra_bytes in variants:
        res_g, res_b = encode(log.g, "g"), encode(log.b, "b")
        if decode is not None and not (np.array_equal(decode(res_g, "g"), log.g)
                                       and np.array_equal(decode(res_b, "b"), log.b)):
            raise SystemExit(f"channel_study: {name} does not round-trip on {log.path}")
        band_bytes = value_bytes = 0
        channel_bytes = [0, 0, 0]
        for band in log.bands:
            e0, e1 = band[4], band[5]
            words = np.concatenate([log.r[e0:e1], res_g[e0:e1], res_b[e0:e1]])
            band_bytes += SECTION_OVERHEAD + len(zstd.compress(log.band_payload(band, words)))
            value_bytes += len(zstd.compress(planes(words)))
            for c, w in enumerate((log.r, res_g, res_b)):
                channel_bytes[c] += len(zstd.compress(planes(w[e0:e1])))
        file_bytes = log.table_bytes + band_bytes + extra_bytes
        rows.append({
            "log": Path(log.path).name, "variant": name,
            "value_B_per_entry": value_bytes / log.entries,
            "r_B_per_entry": channel_bytes[0] / log.entries,
            "g_B_per_entry": channel_bytes[1] / log.entries,
            "b_B_per_entry": channel_bytes[2] / log.entries,
            "zero_g_residuals": float(np.mean(res_g == 0)),
            "zero_b_residuals": float(np.mean(res_b == 0)),
            "median_g_residual_bits": float(np.median(residual_bits(res_g))),
            "extra_bytes": extra_bytes,
            "file_B_per_pixel": file_bytes / log.pixels,
        })
    return rows


def residual_bits(words):
    """Significant bits of each residual word (32 minus its leading zeros)."""
    bits = np.zeros(len(words), np.int64)
    w = words.astype(np.uint64)
    for shift in (16, 8, 4, 2, 1):
        big = w >= (np.uint64(1) << np.uint64(shift))
        bits += np.where(big, shift, 0)
        w = np.where(big, w >> np.uint64(shift), w)
    return bits + (w > 0)


def variants_of(log, zstd):
    mb = log.mantissa_bits
    channel = {"g": log.g, "b": log.b}
    out = [("plain", lambda x, c: x.copy(), lambda res, c: res, 0)]
    for kind in ("xor", "diff"):
        fwd, inv = residual_pair(kind, mb)
        out.append((f"{kind} R", lambda x, c, f=fwd: f(x, log.r),
                    lambda res, c, i=inv: i(res, log.r), 0))
    groups = Groups(log.keys)
    local = Groups(log.keys, log.band_of_entry)
    for ratio_of, grp, label in (("last", groups, "last"), ("running", groups, "running"),
                                 ("last", local, "band-local last")):
        for kind in ("xor", "diff"):
            out.append((f"{label} {kind}",
                        lambda x, c, k=kind, g=grp, ro=ratio_of:
                            learnt(g, log.r, x, (k, None), mb, ro),
                        lambda res, c, k=kind, g=grp, ro=ratio_of: learnt(g, log.r, None, (k, res),
                                                                          mb, ro), 0))
    # Not a coding: G and B cost nothing, what any prediction from R could reach at best.
    out.append(("bound: G, B free", lambda x, c: np.zeros_like(x), None, 0))
    ratios = {c: table_ratios(log.keys, log.key_count, log.r, channel[c]) for c in "gb"}
    table = np.concatenate([ratios["g"], ratios["b"]]).view(np.uint32)
    table_bytes = SECTION_OVERHEAD + len(zstd.compress(planes(table)))
    for kind in ("xor", "diff"):
        out.append((f"table {kind}",
                    lambda x, c, k=kind: tabled(log.keys, log.r, ratios[c], x, (k, None), mb),
                    lambda res, c, k=kind: tabled(log.keys, log.r, ratios[c], None, (k, res), mb),
                    table_bytes))
    return out


def constant_tolerance(log):
    """1e-4, or twice the rounding of a reduced log's values."""
    return max(1e-4, 2.0 ** (1 - log.mantissa_bits))


def constant_ratio_share(log, x_bits):
    """The share of entries whose key has one G/R (or B/R) over the whole log, to
    constant_tolerance relatively: where the idea's premise holds (entries with R = 0 and keys
    seen once left out of both counts)."""
    tolerance = constant_tolerance(log)
    r = as_f32(log.r).astype(np.float64)
    keep = r > 0
    keys, q = log.keys[keep], as_f32(x_bits).astype(np.float64)[keep] / r[keep]
    order = np.argsort(keys, kind="stable")
    keys, q = keys[order], q[order]
    starts = np.flatnonzero(np.concatenate([[True], keys[1:] != keys[:-1]]))
    sizes = np.diff(np.concatenate([starts, [len(keys)]]))
    low, high = np.minimum.reduceat(q, starts), np.maximum.reduceat(q, starts)
    with np.errstate(all="ignore"):
        constant = (high - low) <= tolerance * np.abs(high)
    seen_twice = sizes > 1
    return float(np.sum(sizes[constant & seen_twice]) / max(1, np.sum(sizes[seen_twice])))


def reproduce(log, zstd):
    """Today's layout re-encoded must be the file's bands, raw and compressed."""
    same_raw = same_frame = 0
    for band in log.bands:
        tag, stream, raw = log.sections[band[6]]
        e0, e1 = band[4], band[5]
        r = log.r[e0:e1]
        words = np.concatenate([r, log.g[e0:e1] ^ r, log.b[e0:e1] ^ r])
        payload = log.band_payload(band, words)
        same_raw += payload == zstd.decompress(stream, raw)
        same_frame += zstd.compress(payload) == stream
    return same_raw, same_frame


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("logs", nargs="+")
    parser.add_argument("--csv", help="write every row here")
    args = parser.parse_args()
    zstd = Zstd()
    all_rows = []
    for path in args.logs:
        log = Log(path, zstd)
        same_raw, same_frame = reproduce(log, zstd)
        print(f"\n{Path(path).name}: {log.pixels} pixels, {log.entries} entries "
              f"({log.entries / log.pixels:.1f}/px), {log.key_count} keys, "
              f"{log.mantissa_bits} mantissa bits; file {log.file_bytes / log.pixels:.1f} B/px")
        print(f"  reproduction (libzstd {zstd.version}): {same_raw} of {len(log.bands)} bands "
              f"re-encoded byte for byte, {same_frame} compress to the file's frames")
        rows = measure(log, zstd, variants_of(log, zstd))
        today = next(r for r in rows if r["variant"] == "xor R")
        print(f"  tables {log.table_bytes / log.pixels:.1f} B/px; G == R on "
              f"{today['zero_g_residuals']:.1%} of entries, B == R on "
              f"{today['zero_b_residuals']:.1%}; the key's G/R constant "
              f"({constant_tolerance(log):.0e}) on {constant_ratio_share(log, log.g):.1%}, "
              f"B/R on {constant_ratio_share(log, log.b):.1%}")
        print("  | variant | values B/entry | R / G / B alone, B/entry | G residual 0 | "
              "median G residual bits | file B/px | vs today |")
        print("  |---|---|---|---|---|---|---|")
        for r in rows:
            print(f"  | {r['variant']} | {r['value_B_per_entry']:.2f} | {r['r_B_per_entry']:.2f} / "
                  f"{r['g_B_per_entry']:.2f} / {r['b_B_per_entry']:.2f} | "
                  f"{r['zero_g_residuals']:.1%} | "
                  f"{r['median_g_residual_bits']:.0f} | {r['file_B_per_pixel']:.0f} | "
                  f"{r['file_B_per_pixel'] / today['file_B_per_pixel'] - 1:+.1%} |")
        all_rows += rows
        if same_raw != len(log.bands):
            raise SystemExit("channel_study: the bands do not re-encode to the file's bytes")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(all_rows[0]))
            writer.writeheader()
            writer.writerows(all_rows)


if __name__ == "__main__":
    main()
