"""Compares the physics of two run folders: a reference build's and the
current one's. Prints what differs; exit 0 when nothing does, 1 otherwise.

    compare_run_folders.py REFERENCE_DIR CURRENT_DIR

What must match, and how:
- ParaView frames (.vti, .vtp): decoded to arrays (raw or zlib-compressed
  appended data, or ASCII), every array of the reference's CellData,
  PointData, Points and Verts byte for byte in the current file. The current
  file may carry more: FieldData and arrays the reference lacks.
- CSV files: every line that is not a '#' comment, byte for byte (the units
  line is new).
- summary.json: every key of the reference, with its value, in the current
  one, numbers compared as numbers (closing facts were strings), timings,
  the scene path and the provenance left out.
- checkpoints (*.state): left to the caller (they hold wall-clock fields).
- PNG snapshots: by name only (their drawing is not physics).
- every other file (.pvd, scene.pbtxt): byte for byte.
Files only in the current folder are allowed when they are new outputs
(grains.csv); a file only in the reference is a difference.
"""
import base64
import json
import os
import re
import struct
import sys
import xml.etree.ElementTree as ET
import zlib

NEW_OUTPUTS = {"grains.csv"}
# Values that changed by design: the packing fraction of a grain-file column,
# 0 in the reference, now measured.
CHANGED = {".grains.packing_fraction"}
VOLATILE = re.compile(r"^(scene_file|time_split|wall_time_s|steps_per_second|mlups|provenance"
                      r"|.*_wall_seconds|.*_seconds_per_step|.*_compute_s)$")


def base64_run(text, at, nbytes):
    """nbytes decoded from the base64 run that starts at character `at`."""
    chars = 4 * ((nbytes + 2) // 3)
    return base64.b64decode(text[at:at + chars])[:nbytes]


def vtk_arrays(path):
    """{(section, name): bytes} for every DataArray outside FieldData. The
    appended section may be raw (the reference build) or base64 (now): the
    decoded values are compared, not the encoding."""
    data = open(path, "rb").read()
    marker = data.find(b"<AppendedData")
    head = data if marker < 0 else data[:marker]
    appended = b""
    encoded = False
    if marker >= 0:
        tag_end = data.index(b">", marker)
        encoded = b'encoding="base64"' in data[marker:tag_end]
        start = data.index(b"_", tag_end) + 1
        appended = data[start:]
    root = ET.fromstring(head.decode("latin-1") + ("" if marker < 0 else "</VTKFile>"))
    compressed = root.get("compressor") == "vtkZLibDataCompressor"
    if root.get("header_type", "UInt32") != "UInt64":
        raise ValueError("%s: header_type %s" % (path, root.get("header_type")))
    out = {}

    def walk(element, section):
        for child in element:
            if child.tag == "FieldData":
                continue
            if child.tag == "DataArray":
                out[(section, child.get("Name"))] = array_bytes(child)
            else:
                walk(child, child.tag)

    def raw_block(offset, text=None):
        """The block at offset as raw bytes: header(s) then payload. From the
        appended section, or from a DataArray's base64 text (format binary)."""
        if text is None and not encoded:
            return appended[offset:]
        source = appended if text is None else text
        if not compressed:
            (n,) = struct.unpack_from("<Q", base64_run(source, offset, 8))
            return base64_run(source, offset, 8 + n)
        (blocks,) = struct.unpack_from("<Q", base64_run(source, offset, 8))
        header_bytes = 24 + 8 * blocks
        header = base64_run(source, offset, header_bytes)
        sizes = struct.unpack_from("<%dQ" % blocks, header, 24)
        streams = base64_run(source, offset + 4 * ((header_bytes + 2) // 3), sum(sizes))
        return header + streams

    def array_bytes(array):
        if array.get("format") == "ascii":
            return " ".join((array.text or "").split()).encode()
        if array.get("format") == "binary":
            block = raw_block(0, "".join((array.text or "").split()).encode())
        else:
            block = raw_block(int(array.get("offset")))
        if not compressed:
            (n,) = struct.unpack_from("<Q", block, 0)
            return block[8:8 + n]
        blocks, _, _ = struct.unpack_from("<QQQ", block, 0)
        sizes = struct.unpack_from("<%dQ" % blocks, block, 24)
        at = 24 + 8 * blocks
        pieces = []
        for size in sizes:
            pieces.append(zlib.decompress(block[at:at + size]))
            at += size
        return b"".join(pieces)

    walk(root, "VTKFile")
    return out


def number_or_text(value):
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        if value in ("true", "false"):  # closing facts were strings
            return value == "true"
        try:
            return float(value)
        except ValueError:
            return value
    if isinstance(value, list):
        return [number_or_text(v) for v in value]
    if isinstance(value, dict):
        return {k: number_or_text(v) for k, v in value.items() if not VOLATILE.match(k)}
    return value


def missing_or_different(reference, current, where=""):
    problems = []
    if isinstance(reference, dict):
        if not isinstance(current, dict):
            return ["%s: not an object" % where]
        for key, value in reference.items():
            if "%s.%s" % (where, key) in CHANGED:
                continue
            if key not in current:
                problems.append("%s.%s: missing" % (where, key))
            else:
                problems += missing_or_different(value, current[key], "%s.%s" % (where, key))
        return problems
    if reference != current:
        problems.append("%s: %r != %r" % (where, reference, current))
    return problems


def compare_file(a, b, name):
    if name.endswith((".vti", ".vtp")):
        ref, cur = vtk_arrays(a), vtk_arrays(b)
        problems = []
        for key, value in ref.items():
            if key not in cur:
                problems.append("%s: array %s/%s missing" % (name, *key))
            elif cur[key] != value:
                problems.append("%s: array %s/%s differs" % (name, *key))
        return problems
    if name.endswith(".csv"):
        def rows(path):
            return [l for l in open(path, "rb").read().split(b"\n") if not l.startswith(b"#")]
        return [] if rows(a) == rows(b) else ["%s: rows differ" % name]
    if os.path.basename(name) == "summary.json":
        ref = number_or_text(json.load(open(a)))
        cur = number_or_text(json.load(open(b)))
        return ["summary.json%s" % p for p in missing_or_different(ref, cur)]
    if name.endswith(".png"):
        return []
    if open(a, "rb").read() != open(b, "rb").read():
        return ["%s: bytes differ" % name]
    return []


def files(folder):
    out = set()
    for base, _, names in os.walk(folder):
        for n in names:
            out.add(os.path.relpath(os.path.join(base, n), folder))
    return out


def main(reference, current):
    ref, cur = files(reference), files(current)
    problems = ["only in the reference: %s" % f for f in sorted(ref - cur)]
    problems += ["only in the current run: %s" % f for f in sorted(cur - ref)
                 if os.path.basename(f) not in NEW_OUTPUTS]
    for name in sorted(ref & cur):
        if name.endswith(".state"):
            continue
        problems += compare_file(os.path.join(reference, name), os.path.join(current, name), name)
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
