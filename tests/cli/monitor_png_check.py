#!/usr/bin/python3
"""PNG checks for the monitoring tests, with the standard library alone.

    monitor_png_check.py size FILE WIDTH HEIGHT       decodes FILE fully, checks its size
    monitor_png_check.py colour FILE R G B MIN [BOX]  at least MIN pixels of that colour (+-8)
    monitor_png_check.py differ A B [BOX]             the two images differ inside BOX
BOX is x0,y0,x1,y1 in pixels (default: the whole image). Exit 0 when the check holds.
"""
import struct
import sys
import zlib


def decode(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if zlib.crc32(kind + body) != struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]:
            raise ValueError(f"{path}: bad CRC in {kind!r}")
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        raise ValueError(f"{path}: only 8-bit RGB/RGBA, non-interlaced")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    if len(raw) != height * (stride + 1):
        raise ValueError(f"{path}: pixel data of {len(raw)} bytes for {width}x{height}")
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def box(arguments, width, height):
    if not arguments:
        return 0, 0, width, height
    x0, y0, x1, y1 = (int(v) for v in arguments[0].split(","))
    return max(0, x0), max(0, y0), min(width, x1), min(height, y1)


def main(argv):
    check = argv[1]
    if check == "size":
        width, height, _ = decode(argv[2])
        ok = (width, height) == (int(argv[3]), int(argv[4]))
        print(f"{argv[2]}: {width}x{height}")
        return 0 if ok else 1
    if check == "colour":
        width, height, rows = decode(argv[2])
        target = tuple(int(v) for v in argv[3:6])
        x0, y0, x1, y1 = box(argv[7:], width, height)
        count = sum(1 for y in range(y0, y1) for x in range(x0, x1)
                    if all(abs(p - q) <= 8 for p, q in zip(rows[y][x], target)))
        print(f"{argv[2]}: {count} pixels near {target}")
        return 0 if count >= int(argv[6]) else 1
    if check == "differ":
        wa, ha, a = decode(argv[2])
        wb, hb, b = decode(argv[3])
        if (wa, ha) != (wb, hb):
            return 0
        x0, y0, x1, y1 = box(argv[4:], wa, ha)
        changed = sum(1 for y in range(y0, y1) for x in range(x0, x1) if a[y][x] != b[y][x])
        print(f"{changed} pixels changed inside {x0},{y0},{x1},{y1}")
        return 0 if changed > 0 else 1
    raise SystemExit(__doc__)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
