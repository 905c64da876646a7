#!/usr/bin/env python3
"""How small could a log's pixel bands be? Re-encode the TILE payload of v1 logs other ways.

For each log, the bands (16 rows, as v1 writes them) are re-encoded and compressed with zlib at
level 6, as v1 does: "v1" (the format as it is: per pixel, count and alpha, then per entry key
and RGB, all 32-bit), "planar" (each field an array, bytes split into planes as OpenEXR's ZIP
predictor does), "planar-sorted" (also entries sorted by key id within a pixel, ids delta-coded),
and "planar-sorted-half" (also RGB as half floats: the "optional half-precision log" of
DESIGN.md). The tables are the log's own compressed INFO, KIND and KEYS sections. Writes
encoding.csv. Standard library only (reads logs with lpl.py).
"""

import argparse
import array
import csv
import struct
import sys
import zlib
from pathlib import Path

import lpl

BAND_ROWS = 16


def planes(data, width):
    """The bytes of `width`-byte words regrouped plane by plane (byte 0 of every word first)."""
    return b"".join(data[i::width] for i in range(width))


def v1(band):
    out = bytearray()
    for alpha, entries in band:
        out += struct.pack("<If", len(entries), alpha)
        for entry in entries:
            out += struct.pack("<Ifff", *entry)
    return bytes(out)


def planar(band, sort=False, half=False):
    counts, alphas, keys = array.array("I"), array.array("f"), array.array("I")
    rgb = [array.array("f") for _ in range(3)]
    for alpha, entries in band:
        counts.append(len(entries))
        alphas.append(alpha)
        previous = 0
        for key, *value in (sorted(entries) if sort else entries):
            keys.append(key - previous if sort else key)
            previous = key if sort else 0
            for channel, v in zip(rgb, value):
                channel.append(v)
    parts = [planes(counts.tobytes(), 4), planes(alphas.tobytes(), 4),
             planes(keys.tobytes(), 4)]
    for channel in rgb:
        if half:
            parts.append(planes(struct.pack(f"<{len(channel)}e", *channel), 2))
        else:
            parts.append(planes(channel.tobytes(), 4))
    return b"".join(parts)


ENCODINGS = {
    "v1": v1,
    "planar": planar,
    "planar-sorted": lambda band: planar(band, sort=True),
    "planar-sorted-half": lambda band: planar(band, sort=True, half=True),
}


def table_bytes(path):
    """The signature and the INFO, KIND and KEYS sections, as stored in the file."""
    data = Path(path).read_bytes()
    at, total = 8, 8
    trailer = lpl.trailer_size(lpl.MAGICS[data[:8]])
    while at < len(data):
        tag, _, stored, _ = lpl.SECTION_HEADER.unpack_from(data, at)
        size = lpl.SECTION_HEADER.size + stored + trailer
        total += size if tag in (b"INFO", b"KIND", b"KEYS") else 0
        at += size
    return total


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="results/log_size")
    parser.add_argument("logs", nargs="+", type=Path)
    args = parser.parse_args()
    rows = []
    for path in args.logs:
        log = lpl.read(path)
        if not log.pixels:
            sys.exit(f"encoding_study.py: {path} has no pixels")
        entries = sum(len(e) for _, e in log.pixels)
        step = BAND_ROWS * log.width
        bands = [log.pixels[i:i + step] for i in range(0, len(log.pixels), step)]
        tables = table_bytes(path)
        end = lpl.SECTION_HEADER.size + 4 + len(
            zlib.compress(struct.pack("<QI", entries, len(bands)), 6))
        for name, encode in ENCODINGS.items():
            # Each band a section as in v1: 24-byte header, the zlib stream, 4-byte CRC.
            payload = sum(len(zlib.compress(encode(b), 6)) + 28 for b in bands)
            rows.append({
                "log": path.name, "pixels": len(log.pixels), "entries": entries,
                "encoding": name, "table_bytes": tables, "payload_bytes": payload,
                "payload_bytes_per_entry": round(payload / max(entries, 1), 2),
                "bytes_per_pixel": round((tables + payload + end) / len(log.pixels), 1),
            })
        print(f"encoding_study.py: {path.name}", flush=True)
    with open(args.out / "encoding.csv", "w", newline="", encoding="utf-8") as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
