#!/usr/bin/env python3
"""Writes hand-made hostile C3D inputs into fuzz/regressions/ (each one a shape of damage the reader
must survive). The 11-minute libFuzzer run of 2026-12-13 found no crash; these keep the edge cases
it explored under test. Run: python3 fuzz/make_regressions.py"""
import os, struct

out = os.path.join(os.path.dirname(__file__), "regressions")
os.makedirs(out, exist_ok=True)

def header(points=1, analog=0, first=1, last=10, scale=-1.0, data_block=3, spf=0, rate=100.0, nev=0):
    h = bytearray(512)
    h[0], h[1] = 2, 0x50
    struct.pack_into("<HHHHHfHHf", h, 2, points, analog, first, last, 0, scale, data_block, spf, rate)
    struct.pack_into("<HH", h, 298, 12345, nev)
    return h

def item(name, gid, body, next_ptr=None):
    b = bytearray([len(name), gid & 0xFF]) + name.encode()
    b += struct.pack("<h", len(body) + 2 if next_ptr is None else next_ptr) + body
    return b

def param(name, gid, type_, dims, data, next_ptr=None):
    body = bytearray([type_ & 0xFF, len(dims)]) + bytes(dims) + data + b"\x00"
    return item(name, gid, body, next_ptr)

def params(*items, nblocks=1):
    p = bytearray([1, 0x50, nblocks, 84]) + b"".join(items) + b"\x00\x00"
    return p + bytearray(512 * nblocks - len(p)) if len(p) < 512 * nblocks else p

cases = {}
# 65535 points claimed by a 1.5 KB file: nothing may be allocated from the claim.
cases["huge-point-count"] = header(points=65535, last=65535) + params(item("POINT", -1, b"\x00")) + bytearray(512)
# A parameter whose 7 dimensions of 255 multiply to 7e16 elements.
cases["huge-dims"] = header() + params(item("POINT", -1, b"\x00"), param("LABELS", 1, -1, [255] * 7, b"")) + bytearray(512)
# Dimensions whose product is 2^64: a 64-bit multiply wraps to 0 elements.
cases["dims-product-wraps"] = header() + params(item("ANALOG", -1, b"\x00"), param("OFFSET", 1, 2, [128] * 9 + [2], b"")) + bytearray(512)
# Found by libFuzzer (2026-12-13): a Char parameter with 255 dimensions whose product overflows before
# a zero dimension makes it empty; a saturating element count must still be zero.
cases["char-dims-overflow-then-zero"] = header() + params(item("POINT", -1, b"\x00"),
                                                           param("DESCRIPTIONS", 1, -1, [255] * 90 + [0] + [32] * 10, b"")) + bytearray(512)
# A pointer that points back at its own item (an endless loop for a naive reader).
cases["pointer-loop"] = header() + params(item("POINT", -1, b"\x00"), param("USED", 1, 2, [], b"\x01\x00", next_ptr=-6)) + bytearray(512)
# Header event count 300 (at most 18 fit) and NaN / infinite event times.
h = header(nev=300)
struct.pack_into("<ff", h, 304, float("nan"), float("inf"))
cases["header-events"] = h + params(item("POINT", -1, b"\x00")) + bytearray(512)
# EVENT:USED far larger than EVENT:TIMES, and labels with control bytes.
cases["event-group"] = header() + params(item("EVENT", -1, b"\x00"), param("USED", 1, 2, [], struct.pack("<h", 32000)),
                                         param("TIMES", 1, 4, [2, 1], struct.pack("<ff", 0, 1e30)),
                                         param("LABELS", 1, -1, [4, 1], b"\x01\x02<>")) + bytearray(512)
# Data start inside the parameter section and a frame range that wraps (last < first).
cases["data-start-inside-header"] = header(data_block=1, first=500, last=3) + params(item("POINT", -1, b"\x00"))
# DEC processor byte with float scale bytes that decode to zero and denormals.
p = params(item("POINT", -1, b"\x00"))
p[3] = 85
h = header(scale=0.0)
h[12:16] = b"\x00\x00\x01\x00"
cases["dec-zero-scale"] = h + p + bytearray(512)
# Analog channels x samples per frame that overflow the header word, with no ANALOG group.
cases["analog-overflow"] = header(points=0, analog=65535, spf=65535) + params(item("POINT", -1, b"\x00")) + bytearray(4096)
# Found by review (2026-12-18): no samples-per-frame in the header, so ANALOG:RATE / POINT:RATE is
# taken; a ratio of 1e28 (or 2^62 x 100 / 100) made the frame size wrap in 64 bits and the analog
# buffer empty, and decoding wrote past it (a crash).
for tag, rate in (("analog-rate-ratio-huge", 1e30), ("analog-rate-ratio-wraps", float(2 ** 62) * 100)):
    cases[tag] = header(points=1, last=4) + params(item("ANALOG", -1, b"\x00"), param("USED", 1, 2, [], struct.pack("<h", 38)),
                                                   param("RATE", 1, 4, [], struct.pack("<f", rate))) + bytearray(512)
# TRIAL:ACTUAL_START_FIELD near 2^31 and ACTUAL_END_FIELD past it: first_frame + frames - 1
# overflowed int.
start = 2 ** 31 - 10
end = start + 254
cases["first-frame-overflow"] = header(points=1, last=255) + params(
    item("TRIAL", -1, b"\x00"),
    param("ACTUAL_START_FIELD", 1, 2, [2], struct.pack("<HH", start & 0xFFFF, start >> 16)),
    param("ACTUAL_END_FIELD", 1, 2, [2], struct.pack("<HH", end & 0xFFFF, end >> 16))) + bytearray(512 * 8)

for name, data in cases.items():
    with open(os.path.join(out, name + ".bin"), "wb") as f:
        f.write(bytes(data))
print(f"wrote {len(cases)} files to {out}")
