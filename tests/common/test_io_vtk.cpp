// VTK XML writers: the files parse as XML (a small strict reader below) with
// the element structure ParaView expects (VTK file format documentation,
// "VTK XML Formats"), and every array reads back with the right size and the
// exact values, in the ASCII, uncompressed binary and zlib-compressed binary
// encodings (each DataArray's base64 text decoded here, and the compressed
// blocks with zlib's uncompress, as the format documentation lays them out).
// The whole file must be XML, without an appended section.
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

#include "io/vtk.h"

namespace fs = std::filesystem;
using cosim::io::PvdSeries;
using cosim::io::VtkEncoding;
using cosim::io::VtkImageData;
using cosim::io::VtkPolyData;

namespace {

// ---- a minimal strict XML reader: elements, attributes, text; throws on any
// malformation. An <AppendedData> section is refused: the writers put every
// value inline.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<std::unique_ptr<Element>> children;

  const Element& child(const std::string& n) const {
    for (const auto& c : children)
      if (c->name == n) return *c;
    throw std::runtime_error("no child " + n + " in " + name);
  }
  std::vector<const Element*> all(const std::string& n) const {
    std::vector<const Element*> out;
    for (const auto& c : children)
      if (c->name == n) out.push_back(c.get());
    return out;
  }
  const std::string& attribute(const std::string& n) const {
    const auto it = attributes.find(n);
    if (it == attributes.end()) throw std::runtime_error("no attribute " + n + " on " + name);
    return it->second;
  }
};

class XmlReader {
 public:
  explicit XmlReader(std::string text) : s_(std::move(text)) {}

  std::unique_ptr<Element> parse() {
    skip_space();
    if (s_.compare(i_, 5, "<?xml") == 0) {
      const size_t end = s_.find("?>", i_);
      if (end == std::string::npos) fail("unterminated declaration");
      i_ = end + 2;
    }
    skip_space();
    auto root = element();
    skip_space();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }
  const std::string& text() const { return s_; }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("XML error at byte " + std::to_string(i_) + ": " + why);
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  std::string name() {
    const size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      ++i_;
    if (i_ == start) fail("expected a name");
    return s_.substr(start, i_ - start);
  }
  static std::string unescape(const std::string& v) {
    std::string out;
    for (size_t k = 0; k < v.size(); ++k) {
      if (v[k] != '&') {
        out += v[k];
        continue;
      }
      const size_t end = v.find(';', k);
      const std::string entity = v.substr(k, end - k + 1);
      if (entity == "&amp;")
        out += '&';
      else if (entity == "&lt;")
        out += '<';
      else if (entity == "&gt;")
        out += '>';
      else if (entity == "&quot;")
        out += '"';
      else
        throw std::runtime_error("unknown entity " + entity);
      k = end;
    }
    return out;
  }
  std::unique_ptr<Element> element() {
    if (s_[i_] != '<') fail("expected <");
    ++i_;
    auto e = std::make_unique<Element>();
    e->name = name();
    for (;;) {
      skip_space();
      if (i_ >= s_.size()) fail("unterminated tag");
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return e;
      }
      if (s_[i_] == '>') {
        ++i_;
        break;
      }
      const std::string key = name();
      if (s_[i_] != '=' || s_[i_ + 1] != '"') fail("expected =\"");
      i_ += 2;
      const size_t end = s_.find('"', i_);
      if (end == std::string::npos) fail("unterminated attribute");
      const std::string value = s_.substr(i_, end - i_);
      if (value.find('<') != std::string::npos) fail("< in attribute");
      if (!e->attributes.emplace(key, unescape(value)).second) fail("duplicate attribute");
      i_ = end + 1;
    }
    if (e->name == "AppendedData") fail("an AppendedData section");
    for (;;) {
      const size_t start = i_;
      while (i_ < s_.size() && s_[i_] != '<') ++i_;
      e->text += s_.substr(start, i_ - start);
      if (i_ >= s_.size()) fail("unterminated element " + e->name);
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != e->name) fail("mismatched end tag for " + e->name);
        skip_space();
        if (s_[i_] != '>') fail("expected >");
        ++i_;
        return e;
      }
      e->children.push_back(element());
    }
  }

  std::string s_;
  size_t i_ = 0;
};

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder =
      fs::temp_directory_path() / ("cosim_io_vtk_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

size_t files_in(const fs::path& folder) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++n;
  return n;
}

size_t type_size(const std::string& type) {
  if (type == "Float64" || type == "Int64") return 8;
  if (type == "Float32" || type == "Int32") return 4;
  if (type == "UInt8" || type == "String") return 1;
  throw std::runtime_error("unexpected type " + type);
}

// Standard base64 with '=' padding: `chars` characters from `at`, a
// multiple of 4.
std::string base64_decoded(const std::string& text, size_t at, size_t chars) {
  if (chars % 4 != 0 || at + chars > text.size())
    throw std::runtime_error("base64 run past the end of the file or not whole quads");
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    throw std::runtime_error(std::string("not a base64 character: ") + c);
  };
  std::string out;
  for (size_t q = at; q < at + chars; q += 4) {
    const int a = value(text[q]), b = value(text[q + 1]);
    out += static_cast<char>(a << 2 | b >> 4);
    if (text[q + 2] == '=') break;
    const int c = value(text[q + 2]);
    out += static_cast<char>((b & 15) << 4 | c >> 2);
    if (text[q + 3] == '=') break;
    out += static_cast<char>((c & 3) << 6 | value(text[q + 3]));
  }
  return out;
}

size_t base64_chars(size_t bytes) {
  return (bytes + 2) / 3 * 4;
}

uint64_t uint64_at(const std::string& bytes, size_t at) {
  if (at + 8 > bytes.size()) throw std::runtime_error("header runs past its end");
  uint64_t v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

// The bytes of a binary DataArray (its base64 text, blanks around it
// ignored), decompressed if the file names the zlib compressor.
std::string binary_bytes(const Element& array, const XmlReader& reader) {
  const size_t first = array.text.find_first_not_of(" \n");
  const size_t last = array.text.find_last_not_of(" \n");
  const std::string text =
      first == std::string::npos ? std::string() : array.text.substr(first, last - first + 1);
  const bool compressed =
      reader.text().find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos;
  if (!compressed) {
    // The byte count and the values, encoded together.
    const uint64_t bytes = uint64_at(base64_decoded(text, 0, 12), 0);
    if (base64_chars(8 + bytes) != text.size()) throw std::runtime_error("stray base64 text");
    return base64_decoded(text, 0, text.size()).substr(8);
  }
  // The header first, encoded on its own (its first 24 bytes are 32
  // characters), then the streams.
  const uint64_t blocks = uint64_at(base64_decoded(text, 0, 32), 0);
  const size_t header_chars = base64_chars(24 + 8 * blocks);
  const std::string header = base64_decoded(text, 0, header_chars);
  const uint64_t block_size = uint64_at(header, 8);
  const uint64_t last_size = uint64_at(header, 16);
  uint64_t stream_bytes = 0;
  for (uint64_t b = 0; b < blocks; ++b) stream_bytes += uint64_at(header, 24 + 8 * b);
  if (header_chars + base64_chars(stream_bytes) != text.size())
    throw std::runtime_error("stray base64 text");
  const std::string streams = base64_decoded(text, header_chars, base64_chars(stream_bytes));
  if (streams.size() != stream_bytes) throw std::runtime_error("streams shorter than stated");
  std::string out;
  size_t at = 0;
  for (uint64_t b = 0; b < blocks; ++b) {
    const uint64_t compressed_size = uint64_at(header, 24 + 8 * b);
    uLongf expected = (b + 1 == blocks && last_size != 0) ? last_size : block_size;
    std::string piece(expected, '\0');
    uLongf got = expected;
    if (uncompress(reinterpret_cast<Bytef*>(piece.data()), &got,
                   reinterpret_cast<const Bytef*>(streams.data() + at), compressed_size) != Z_OK ||
        got != expected)
      throw std::runtime_error("a compressed block does not inflate to its stated size");
    out += piece;
    at += compressed_size;
  }
  return out;
}

// The values of one DataArray as doubles, from any encoding.
std::vector<double> array_values(const Element& array, const XmlReader& reader) {
  const std::string& type = array.attribute("type");
  std::vector<double> out;
  if (array.attribute("format") == "ascii") {
    std::istringstream in(array.text);
    double v;
    while (in >> v) out.push_back(v);
    return out;
  }
  EXPECT_EQ(array.attribute("format"), "binary");
  const std::string bytes_read = binary_bytes(array, reader);
  const uint64_t bytes = bytes_read.size();
  const size_t size = type_size(type);
  if (bytes % size != 0) throw std::runtime_error("block size not a multiple of the type");
  const char* data = bytes_read.data();
  for (size_t k = 0; k < bytes / size; ++k) {
    const char* p = data + k * size;
    if (type == "Float64") {
      double v;
      std::memcpy(&v, p, 8);
      out.push_back(v);
    } else if (type == "Float32") {
      float v;
      std::memcpy(&v, p, 4);
      out.push_back(v);
    } else if (type == "Int64") {
      int64_t v;
      std::memcpy(&v, p, 8);
      out.push_back(static_cast<double>(v));
    } else if (type == "Int32") {
      int32_t v;
      std::memcpy(&v, p, 4);
      out.push_back(v);
    } else {
      out.push_back(static_cast<unsigned char>(*p));
    }
  }
  return out;
}

const Element& array_named(const Element& parent, const std::string& name) {
  for (const auto* a : parent.all("DataArray"))
    if (a->attribute("Name") == name) return *a;
  throw std::runtime_error("no DataArray " + name);
}

class VtkEncodings : public ::testing::TestWithParam<VtkEncoding> {};

}  // namespace

TEST_P(VtkEncodings, ImageDataArraysReadBackExactly) {
  const int nx = 5, ny = 3;
  const size_t n = nx * ny;
  std::vector<double> depth(n), ux(n), uy(n);
  std::vector<float> fill(n);
  std::vector<uint8_t> type(n);
  for (size_t i = 0; i < n; ++i) {
    depth[i] = 0.1 * static_cast<double>(i) + 1.0 / 3.0;
    fill[i] = static_cast<float>(i) / 7.0f;
    type[i] = static_cast<uint8_t>(i % 4);
    ux[i] = -static_cast<double>(i) * 1e-3;
    uy[i] = 2.0 / (1.0 + static_cast<double>(i));
  }
  VtkImageData image({nx, ny, 1}, {0.0, -0.5, 0.0}, {0.01, 0.01, 0.01});
  image.cell_data().add_scalars("depth", depth);
  image.cell_data().add_scalars("fill", fill);
  image.cell_data().add_scalars("cell_type", type);
  image.cell_data().add_vectors("velocity", ux, uy);

  const fs::path folder = fresh_folder("vti");
  const fs::path path = folder / "field.vti";
  std::string error;
  ASSERT_TRUE(image.write(path.string(), GetParam(), &error)) << error;
  EXPECT_EQ(files_in(folder), 1u);

  XmlReader reader(read_all(path));
  const auto root = reader.parse();
  EXPECT_EQ(root->name, "VTKFile");
  EXPECT_EQ(root->attribute("type"), "ImageData");
  const Element& grid = root->child("ImageData");
  EXPECT_EQ(grid.attribute("WholeExtent"), "0 5 0 3 0 0");
  EXPECT_EQ(grid.attribute("Origin"), "0 -0.5 0");
  EXPECT_EQ(grid.attribute("Spacing"), "0.01 0.01 0.01");
  const Element& cells = grid.child("Piece").child("CellData");
  ASSERT_EQ(cells.all("DataArray").size(), 4u);

  const auto depth_read = array_values(array_named(cells, "depth"), reader);
  ASSERT_EQ(depth_read.size(), n);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(depth_read[i], depth[i]);
  EXPECT_EQ(array_named(cells, "fill").attribute("type"), "Float32");
  const auto fill_read = array_values(array_named(cells, "fill"), reader);
  ASSERT_EQ(fill_read.size(), n);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(static_cast<float>(fill_read[i]), fill[i]);
  EXPECT_EQ(array_named(cells, "cell_type").attribute("type"), "UInt8");
  const auto type_read = array_values(array_named(cells, "cell_type"), reader);
  ASSERT_EQ(type_read.size(), n);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(type_read[i], type[i]);
  const Element& velocity = array_named(cells, "velocity");
  EXPECT_EQ(velocity.attribute("NumberOfComponents"), "3");
  const auto velocity_read = array_values(velocity, reader);
  ASSERT_EQ(velocity_read.size(), 3 * n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(velocity_read[3 * i], ux[i]);
    EXPECT_EQ(velocity_read[3 * i + 1], uy[i]);
    EXPECT_EQ(velocity_read[3 * i + 2], 0.0);
  }
  fs::remove_all(folder);
}

TEST_P(VtkEncodings, PolyDataOfDiscsReadsBack) {
  const std::vector<double> x = {0.1, 0.2, 0.35}, y = {0.05, 0.15, 0.4};
  const std::vector<double> radius = {0.01, 0.02, 0.005};
  const std::vector<double> vx = {1, 2, 3}, vy = {-1, -2, -3};
  const std::vector<int32_t> id = {7, 8, 9};
  VtkPolyData discs(x, y);
  discs.point_data().add_scalars("radius", radius);
  discs.point_data().add_scalars("id", id);
  discs.point_data().add_vectors("velocity", vx, vy);

  const fs::path folder = fresh_folder("vtp");
  const fs::path path = folder / "grains.vtp";
  ASSERT_TRUE(discs.write(path.string(), GetParam()));
  XmlReader reader(read_all(path));
  const auto root = reader.parse();
  EXPECT_EQ(root->attribute("type"), "PolyData");
  const Element& piece = root->child("PolyData").child("Piece");
  EXPECT_EQ(piece.attribute("NumberOfPoints"), "3");
  EXPECT_EQ(piece.attribute("NumberOfVerts"), "3");
  const auto points = array_values(piece.child("Points").child("DataArray"), reader);
  ASSERT_EQ(points.size(), 9u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(points[3 * i], x[i]);
    EXPECT_EQ(points[3 * i + 1], y[i]);
    EXPECT_EQ(points[3 * i + 2], 0.0);
  }
  const auto r = array_values(array_named(piece.child("PointData"), "radius"), reader);
  ASSERT_EQ(r, radius);
  EXPECT_EQ(array_values(array_named(piece.child("PointData"), "id"), reader),
            (std::vector<double>{7, 8, 9}));
  EXPECT_EQ(array_values(array_named(piece.child("PointData"), "velocity"), reader).size(), 9u);
  const auto connectivity = array_values(array_named(piece.child("Verts"), "connectivity"), reader);
  const auto offsets = array_values(array_named(piece.child("Verts"), "offsets"), reader);
  EXPECT_EQ(connectivity, (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(offsets, (std::vector<double>{1, 2, 3}));
  fs::remove_all(folder);
}

INSTANTIATE_TEST_SUITE_P(BothEncodings, VtkEncodings,
                         ::testing::Values(VtkEncoding::kZlibBinary,
                                           VtkEncoding::kUncompressedBinary, VtkEncoding::kAscii),
                         [](const ::testing::TestParamInfo<VtkEncoding>& param_info) {
                           switch (param_info.param) {
                             case VtkEncoding::kAscii:
                               return "Ascii";
                             case VtkEncoding::kUncompressedBinary:
                               return "UncompressedBinary";
                             default:
                               return "ZlibBinary";
                           }
                         });

// Strings of a String DataArray: NUL-terminated bytes (binary) or their
// byte codes closed by 0 (ASCII).
std::vector<std::string> string_values(const Element& array, const XmlReader& reader) {
  const auto codes = array_values(array, reader);
  std::vector<std::string> out(1);
  for (const double c : codes) {
    if (c == 0) {
      out.emplace_back();
    } else {
      out.back() += static_cast<char>(c);
    }
  }
  out.pop_back();
  return out;
}

TEST_P(VtkEncodings, FieldDataPointDataAndLargeArraysReadBack) {
  // 200 x 100 cells of doubles: 160,000 bytes, five 32 KiB blocks and a
  // partial one when compressed.
  const int nx = 200, ny = 100;
  const size_t n = static_cast<size_t>(nx) * ny;
  const size_t points = static_cast<size_t>(nx + 1) * (ny + 1);
  std::vector<double> field(n);
  for (size_t i = 0; i < n; ++i) field[i] = std::sin(0.001 * static_cast<double>(i * i));
  std::vector<float> corner(points);
  for (size_t i = 0; i < points; ++i) corner[i] = static_cast<float>(i % 17) / 16.0f;
  VtkImageData image({nx, ny, 1}, {0, 0, 0}, {0.5, 0.5, 0.5});
  image.cell_data().add_scalars("field", field);
  image.point_data().add_scalars("corner", corner);
  image.field_data().add_number("TIME", 0.125);
  image.field_data().add_integer("step", 42);
  image.field_data().add_strings("scene", {"a & b"});
  image.field_data().add_strings("units", {"field=m", "corner=1"});
  EXPECT_THROW(image.field_data().add_number("step", 1.0), std::invalid_argument);
  EXPECT_THROW(image.field_data().add_strings("none", {}), std::invalid_argument);
  EXPECT_THROW(image.point_data().add_scalars("short", std::vector<double>(n)),
               std::invalid_argument);

  XmlReader reader(image.to_string(GetParam()));
  const auto root = reader.parse();
  if (GetParam() == VtkEncoding::kZlibBinary) {
    EXPECT_EQ(root->attribute("compressor"), "vtkZLibDataCompressor");
  } else {
    EXPECT_EQ(root->attributes.count("compressor"), 0u);
  }
  const Element& grid = root->child("ImageData");
  const Element& field_data = grid.child("FieldData");
  const Element& time = array_named(field_data, "TIME");
  EXPECT_EQ(time.attribute("NumberOfTuples"), "1");
  EXPECT_EQ(array_values(time, reader), (std::vector<double>{0.125}));
  EXPECT_EQ(array_named(field_data, "step").attribute("type"), "Int64");
  EXPECT_EQ(array_values(array_named(field_data, "step"), reader), (std::vector<double>{42}));
  const Element& units = array_named(field_data, "units");
  EXPECT_EQ(units.attribute("type"), "String");
  EXPECT_EQ(units.attribute("NumberOfTuples"), "2");
  EXPECT_EQ(string_values(units, reader), (std::vector<std::string>{"field=m", "corner=1"}));
  EXPECT_EQ(string_values(array_named(field_data, "scene"), reader),
            (std::vector<std::string>{"a & b"}));
  const Element& piece = grid.child("Piece");
  EXPECT_EQ(array_values(array_named(piece.child("CellData"), "field"), reader), field);
  const auto corner_read = array_values(array_named(piece.child("PointData"), "corner"), reader);
  ASSERT_EQ(corner_read.size(), points);
  for (size_t i = 0; i < points; ++i) EXPECT_EQ(static_cast<float>(corner_read[i]), corner[i]);
}

TEST(Vtk, ThreeDimensionalExtentAndEmptyPolyData) {
  VtkImageData volume({2, 3, 4}, {0, 0, 0}, {1, 1, 1});
  volume.cell_data().add_scalars("p", std::vector<double>(24, 1.0));
  XmlReader reader(volume.to_string());
  const auto root = reader.parse();
  EXPECT_EQ(root->child("ImageData").attribute("WholeExtent"), "0 2 0 3 0 4");
  EXPECT_EQ(
      array_values(root->child("ImageData").child("Piece").child("CellData").child("DataArray"),
                   reader)
          .size(),
      24u);

  VtkPolyData none(std::vector<double>{}, std::vector<double>{});
  XmlReader empty_reader(none.to_string());
  const auto empty_root = empty_reader.parse();
  EXPECT_EQ(empty_root->child("PolyData").child("Piece").attribute("NumberOfPoints"), "0");
}

TEST(Vtk, NamesAreEscapedInTheXml) {
  VtkImageData image({1, 1, 1}, {0, 0, 0}, {1, 1, 1});
  image.cell_data().add_scalars("a<b & \"c\"", std::vector<double>{1.0});
  XmlReader reader(image.to_string(VtkEncoding::kAscii));
  const auto root = reader.parse();
  EXPECT_EQ(root->child("ImageData")
                .child("Piece")
                .child("CellData")
                .child("DataArray")
                .attribute("Name"),
            "a<b & \"c\"");
}

TEST(Vtk, WrongSizesAndDuplicateNamesThrow) {
  VtkImageData image({4, 2, 1}, {0, 0, 0}, {1, 1, 1});
  EXPECT_THROW(image.cell_data().add_scalars("short", std::vector<double>(7)),
               std::invalid_argument);
  image.cell_data().add_scalars("ok", std::vector<double>(8));
  EXPECT_THROW(image.cell_data().add_scalars("ok", std::vector<double>(8)), std::invalid_argument);
  EXPECT_THROW(image.cell_data().add_vectors("v", std::vector<double>(8), std::vector<double>(7)),
               std::invalid_argument);
  EXPECT_THROW(VtkImageData({0, 1, 1}, {0, 0, 0}, {1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(VtkPolyData(std::vector<double>(3), std::vector<double>(2)), std::invalid_argument);
}

TEST(Vtk, WriteToAMissingFolderFailsCleanly) {
  const fs::path folder = fresh_folder("missing");
  VtkImageData image({1, 1, 1}, {0, 0, 0}, {1, 1, 1});
  std::string error;
  EXPECT_FALSE(
      image.write((folder / "nope" / "a.vti").string(), VtkEncoding::kUncompressedBinary, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(files_in(folder), 0u);
  fs::remove_all(folder);
}

TEST(Pvd, SeriesIsRewrittenReadablyAfterEveryFrame) {
  const fs::path folder = fresh_folder("pvd");
  PvdSeries series((folder / "fields.pvd").string());
  for (int k = 0; k < 3; ++k) {
    const std::string name = "fields_" + std::to_string(k) + ".vti";
    // The first frame by its path from the working folder, the others by
    // absolute paths.
    const std::string dataset =
        k == 0 ? fs::relative(folder / name).string() : (folder / name).string();
    std::string error;
    ASSERT_TRUE(series.add(0.125 * k, dataset, &error)) << error;
    // After each frame the file on disk is a complete series of k + 1 frames.
    XmlReader reader(read_all(folder / "fields.pvd"));
    const auto root = reader.parse();
    EXPECT_EQ(root->attribute("type"), "Collection");
    const auto datasets = root->child("Collection").all("DataSet");
    ASSERT_EQ(datasets.size(), static_cast<size_t>(k + 1));
    for (int j = 0; j <= k; ++j) {
      EXPECT_EQ(datasets[j]->attribute("file"), "fields_" + std::to_string(j) + ".vti");
      EXPECT_EQ(std::stod(datasets[j]->attribute("timestep")), 0.125 * j);
    }
    EXPECT_EQ(files_in(folder), 1u);  // no temporary left beside it
  }
  fs::remove_all(folder);
}

TEST(Pvd, EntriesAreRelativeToThePvdFolderWhenBothPathsAreRelative) {
  // A run folder given relative to the working folder (the default
  // runs/<scene>/): ParaView reads each entry from the .pvd's folder.
  const fs::path folder = fresh_folder("pvd_relative");
  const fs::path before = fs::current_path();
  fs::current_path(folder);
  fs::create_directories("runs/tank/fields");
  PvdSeries series("runs/tank/fluid.pvd");
  std::string error;
  const bool added = series.add(0.5, "runs/tank/fields/fluid_00000010.vti", &error);
  fs::current_path(before);
  ASSERT_TRUE(added) << error;
  XmlReader reader(read_all(folder / "runs/tank/fluid.pvd"));
  const auto root = reader.parse();
  const auto datasets = root->child("Collection").all("DataSet");
  ASSERT_EQ(datasets.size(), 1u);
  EXPECT_EQ(datasets[0]->attribute("file"), "fields/fluid_00000010.vti");
  fs::remove_all(folder);
}

TEST(Pvd, FailedRewriteKeepsTheEntriesInStepWithTheDisk) {
  const fs::path folder = fresh_folder("pvd_fail");
  PvdSeries series((folder / "gone" / "fields.pvd").string());
  EXPECT_FALSE(series.add(0.0, "a.vti"));
  EXPECT_TRUE(series.entries().empty());
  fs::remove_all(folder);
}
