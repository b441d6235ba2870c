"""A small reader of the VTK XML files a run writes (.vti, .vtp, .pvd).

It reads what ParaView and this project write: ImageData and PolyData, data
arrays inline (ascii or base64 binary) or in the appended block (raw or
base64), uncompressed or zlib-compressed (vtkZLibDataCompressor), with 32- or
64-bit headers, little- or big-endian. Enough to get a run's fields and grain
frames into numpy without VTK; `cosim.open_run` uses VTK's own reader
instead when asked (python3-paraview or python3-vtk9).
"""
import base64
import os
import re
import struct
import xml.etree.ElementTree as ElementTree
import zlib

import numpy as np

_TYPES = {
    "Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2", "Int32": "i4",
    "UInt32": "u4", "Int64": "i8", "UInt64": "u8", "Float32": "f4", "Float64": "f8",
}


class VtkFormatError(ValueError):
    """A file this reader cannot make sense of; the message names the file."""


def read_collection(path):
    """The (time, file) pairs of a .pvd collection, files as absolute paths,
    in the order of the file."""
    try:
        root = ElementTree.parse(path).getroot()
    except (OSError, ElementTree.ParseError) as error:
        raise VtkFormatError(f"{path}: {error}") from None
    folder = os.path.dirname(os.path.abspath(path))
    out = []
    for data_set in root.iter("DataSet"):
        name = data_set.get("file")
        if name is None:
            raise VtkFormatError(f"{path}: a DataSet without a file attribute")
        out.append((float(data_set.get("timestep", "nan")), os.path.join(folder, name)))
    return out


def _split_appended(raw):
    """The appended block's bytes after the '_' marker, and the XML before it
    (which ElementTree can parse once the binary part is cut off)."""
    start = raw.find(b"<AppendedData")
    if start < 0:
        return raw, b"", "raw"
    head_end = raw.index(b">", start) + 1
    header = raw[start:head_end].decode("ascii", "replace")
    encoding = re.search(r'encoding="([^"]+)"', header)
    marker = raw.index(b"_", head_end)
    end = raw.rfind(b"</AppendedData>")
    if end < 0:
        raise VtkFormatError("the appended data block is not closed")
    # The XML without the binary data, closed again for the parser.
    xml = raw[:head_end] + b"</AppendedData>" + raw[end + len(b"</AppendedData>"):]
    return xml, raw[marker + 1:end], encoding.group(1) if encoding else "raw"


class _Decoder:
    def __init__(self, root, appended, appended_encoding):
        self.order = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
        self.header = "u8" if root.get("header_type", "UInt32") == "UInt64" else "u4"
        self.compressed = root.get("compressor", "") != ""
        if self.compressed and "ZLib" not in root.get("compressor"):
            raise VtkFormatError(f"compressor {root.get('compressor')} is not supported")
        self.appended = appended.rstrip() if appended_encoding == "base64" else appended
        self.appended_base64 = appended_encoding == "base64"

    def _header_size(self):
        return 8 if self.header == "u8" else 4

    def _headers(self, data, count):
        return np.frombuffer(data[: count * self._header_size()], self.order + self.header)

    def _decode_blocks(self, data):
        """The payload of a binary array (header(s) first), decompressed."""
        size = self._header_size()
        if not self.compressed:
            length = int(self._headers(data, 1)[0])
            return data[size: size + length]
        blocks = int(self._headers(data, 1)[0])
        header = self._headers(data, 3 + blocks)
        compressed_sizes = header[3:]
        offset = (3 + blocks) * size
        out = []
        for length in compressed_sizes:
            out.append(zlib.decompress(data[offset: offset + int(length)]))
            offset += int(length)
        return b"".join(out)

    def _base64_blocks(self, text):
        """Base64 binary data: the header(s) and the payload are encoded apart
        when compressed, together when not."""
        text = b"".join(text.split())
        size = self._header_size()
        if not self.compressed:
            return self._decode_blocks(base64.b64decode(text))
        # The header is encoded on its own: decode its first block to learn
        # how long it is.
        first = base64.b64decode(text[: 4 * ((3 * size + 2) // 3)])
        blocks = int(self._headers(first, 1)[0])
        header_chars = 4 * (((3 + blocks) * size + 2) // 3)
        header = base64.b64decode(text[:header_chars])
        return self._decode_blocks(header + base64.b64decode(text[header_chars:]))

    def array(self, element):
        if element.get("type") == "String":
            return self._strings(element)
        dtype = _TYPES.get(element.get("type"))
        if dtype is None:
            raise VtkFormatError(f"array {element.get('Name')}: type {element.get('type')}")
        dtype = np.dtype(self.order + dtype)
        components = int(element.get("NumberOfComponents", "1"))
        form = element.get("format", "ascii")
        if form == "ascii":
            values = np.array((element.text or "").split(), dtype=dtype)
        elif form == "binary":
            values = np.frombuffer(self._base64_blocks((element.text or "").encode()), dtype)
        elif form == "appended":
            offset = int(element.get("offset", "0"))
            if self.appended_base64:
                values = np.frombuffer(self._base64_blocks(self.appended[offset:]), dtype)
            else:
                values = np.frombuffer(self._decode_blocks(self.appended[offset:]), dtype)
        else:
            raise VtkFormatError(f"array {element.get('Name')}: format {form}")
        values = values.astype(dtype.newbyteorder("="), copy=False)
        return values.reshape(-1, components) if components > 1 else values


    def _strings(self, element):
        """A String array: its strings, each closed by a 0 byte (in ASCII,
        each byte written as a number)."""
        form = element.get("format", "ascii")
        if form == "ascii":
            raw = bytes(int(v) for v in (element.text or "").split())
        elif form == "binary":
            raw = self._base64_blocks((element.text or "").encode())
        elif form == "appended":
            offset = int(element.get("offset", "0"))
            if self.appended_base64:
                raw = self._base64_blocks(self.appended[offset:])
            else:
                raw = self._decode_blocks(self.appended[offset:])
        else:
            raise VtkFormatError(f"array {element.get('Name')}: format {form}")
        pieces = bytes(raw).split(b"\0")
        if pieces and pieces[-1] == b"":
            pieces.pop()
        return [p.decode("utf-8", "replace") for p in pieces]


def _parse(path):
    try:
        with open(path, "rb") as stream:
            raw = stream.read()
    except OSError as error:
        raise VtkFormatError(f"{path}: {error}") from None
    try:
        xml, appended, encoding = _split_appended(raw)
        root = ElementTree.fromstring(xml)
    except (ValueError, ElementTree.ParseError) as error:
        raise VtkFormatError(f"{path}: {error}") from None
    return root, _Decoder(root, appended, encoding)


def _arrays(parent, decoder, path):
    out = {}
    if parent is None:
        return out
    for element in parent.findall("DataArray"):
        try:
            out[element.get("Name")] = decoder.array(element)
        except (ValueError, IndexError, zlib.error, struct.error) as error:
            raise VtkFormatError(f"{path}: {error}") from None
    return out


def _field_data(root, decoder, path):
    """FieldData (time, units, the scene's name), strings decoded."""
    out = {}
    for parent in root.iter("FieldData"):
        for name, values in _arrays(parent, decoder, path).items():
            element = parent.find(f"DataArray[@Name='{name}']")
            if element is not None and element.get("type") in ("UInt8", "Int8") and \
                    element.get("NumberOfTuples") is not None and values.dtype.kind in "iu":
                out[name] = bytes(values.astype("u1")).decode("utf-8", "replace").rstrip("\0")
            elif element is not None and element.get("type") == "String":
                out[name] = values[0] if len(values) == 1 else values
            else:
                out[name] = values
    return out


def read_image_data(path):
    """A .vti file: a dict with 'origin', 'spacing', 'shape' (ny, nx) of the
    cells, 'cell_data' and 'point_data' (name -> array shaped (ny, nx) or
    (ny, nx, components)), and 'field_data'."""
    root, decoder = _parse(path)
    image = root.find("ImageData")
    if image is None:
        raise VtkFormatError(f"{path}: not an ImageData file")
    extent = [int(v) for v in image.get("WholeExtent").split()]
    nx, ny = extent[1] - extent[0], extent[3] - extent[2]
    piece = image.find("Piece")

    def shaped(arrays, cx, cy):
        out = {}
        for name, values in arrays.items():
            out[name] = values.reshape((cy, cx) + values.shape[1:])
        return out

    return {
        "origin": [float(v) for v in image.get("Origin", "0 0 0").split()],
        "spacing": [float(v) for v in image.get("Spacing", "1 1 1").split()],
        "shape": (ny, nx),
        "cell_data": shaped(_arrays(piece.find("CellData"), decoder, path), max(nx, 1),
                            max(ny, 1)),
        "point_data": shaped(_arrays(piece.find("PointData"), decoder, path), nx + 1, ny + 1),
        "field_data": _field_data(root, decoder, path),
    }


def read_poly_data(path):
    """A .vtp file of points: a dict with 'points' (n, 3), 'point_data'
    (name -> array) and 'field_data'."""
    root, decoder = _parse(path)
    poly = root.find("PolyData")
    if poly is None:
        raise VtkFormatError(f"{path}: not a PolyData file")
    piece = poly.find("Piece")
    points = _arrays(piece.find("Points"), decoder, path)
    coordinates = next(iter(points.values())) if points else np.zeros((0, 3))
    return {
        "points": coordinates.reshape(-1, 3),
        "point_data": _arrays(piece.find("PointData"), decoder, path),
        "field_data": _field_data(root, decoder, path),
    }
