#include "io/vtk.h"

#include <bit>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

#include <zlib.h>

#include "io/atomic_file.h"
#include "io/number_format.h"

namespace cosim::io {

size_t VtkArray::value_count() const {
  if (is_string()) return strings.size();
  return std::visit([](const auto& v) { return v.size(); }, values);
}

const char* VtkArray::vtk_type() const {
  struct Namer {
    const char* operator()(const std::vector<float>&) const { return "Float32"; }
    const char* operator()(const std::vector<double>&) const { return "Float64"; }
    const char* operator()(const std::vector<uint8_t>&) const { return "UInt8"; }
    const char* operator()(const std::vector<int32_t>&) const { return "Int32"; }
    const char* operator()(const std::vector<int64_t>&) const { return "Int64"; }
  };
  if (is_string()) return "String";
  return std::visit(Namer{}, values);
}

// ------------------------------------------------------------------ arrays

void VtkArraySet::check_new(const std::string& name, size_t size) const {
  if (name.empty()) throw std::invalid_argument("VTK array without a name");
  for (const auto& array : arrays_)
    if (array.name == name) throw std::invalid_argument("VTK array name used twice: " + name);
  if (size != tuples_)
    throw std::invalid_argument("VTK array " + name + " has " + std::to_string(size) +
                                " tuples, expected " + std::to_string(tuples_));
}

namespace {

template <typename T>
VtkArray make_scalars(const std::string& name, std::span<const T> values) {
  VtkArray array;
  array.name = name;
  array.components = 1;
  array.values = std::vector<T>(values.begin(), values.end());
  return array;
}

template <typename T>
VtkArray make_vectors(const std::string& name, std::span<const T> x, std::span<const T> y,
                      std::span<const T> z) {
  std::vector<T> interleaved(3 * x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    interleaved[3 * i] = x[i];
    interleaved[3 * i + 1] = y[i];
    interleaved[3 * i + 2] = z.empty() ? T(0) : z[i];
  }
  VtkArray array;
  array.name = name;
  array.components = 3;
  array.values = std::move(interleaved);
  return array;
}

template <typename T>
void check_components(const std::string& name, std::span<const T> x, std::span<const T> y,
                      std::span<const T> z) {
  if (y.size() != x.size() || (!z.empty() && z.size() != x.size()))
    throw std::invalid_argument("VTK vector array " + name + ": components differ in length");
}

}  // namespace

void VtkArraySet::add_scalars(const std::string& name, std::span<const double> values) {
  check_new(name, values.size());
  arrays_.push_back(make_scalars(name, values));
}
void VtkArraySet::add_scalars(const std::string& name, std::span<const float> values) {
  check_new(name, values.size());
  arrays_.push_back(make_scalars(name, values));
}
void VtkArraySet::add_scalars(const std::string& name, std::span<const uint8_t> values) {
  check_new(name, values.size());
  arrays_.push_back(make_scalars(name, values));
}
void VtkArraySet::add_scalars(const std::string& name, std::span<const int32_t> values) {
  check_new(name, values.size());
  arrays_.push_back(make_scalars(name, values));
}
void VtkArraySet::add_vectors(const std::string& name, std::span<const double> x,
                              std::span<const double> y, std::span<const double> z) {
  check_components(name, x, y, z);
  check_new(name, x.size());
  arrays_.push_back(make_vectors(name, x, y, z));
}
void VtkArraySet::add_vectors(const std::string& name, std::span<const float> x,
                              std::span<const float> y, std::span<const float> z) {
  check_components(name, x, y, z);
  check_new(name, x.size());
  arrays_.push_back(make_vectors(name, x, y, z));
}

// ------------------------------------------------------------- field data

void VtkFieldData::check_new(const std::string& name) const {
  if (name.empty()) throw std::invalid_argument("VTK field array without a name");
  for (const auto& array : arrays_)
    if (array.name == name) throw std::invalid_argument("VTK field array name used twice: " + name);
}

void VtkFieldData::add_number(const std::string& name, double value) {
  check_new(name);
  arrays_.push_back({name, 1, std::vector<double>{value}, {}});
}

void VtkFieldData::add_integer(const std::string& name, int64_t value) {
  check_new(name);
  arrays_.push_back({name, 1, std::vector<int64_t>{value}, {}});
}

void VtkFieldData::add_strings(const std::string& name, std::vector<std::string> values) {
  check_new(name);
  if (values.empty()) throw std::invalid_argument("VTK string array without values: " + name);
  for (const auto& v : values)
    if (v.find('\0') != std::string::npos)
      throw std::invalid_argument("VTK string array " + name + " holds a NUL byte");
  arrays_.push_back({name, 1, {}, std::move(values)});
}

void add_frame_stamp(VtkFieldData& field_data, const VtkFrameStamp& stamp,
                     std::vector<std::string> units) {
  field_data.add_number("TIME", stamp.time_s);
  field_data.add_number("TimeValue", stamp.time_s);
  field_data.add_number("T", stamp.time_nondimensional);
  field_data.add_integer("step", stamp.step);
  field_data.add_strings("scene", {stamp.scene.empty() ? std::string("unnamed") : stamp.scene});
  units.insert(units.begin(), {"TIME=s", "TimeValue=s", "T=1", "step=1"});
  field_data.add_strings("units", std::move(units));
}

// ------------------------------------------------------------- XML output

namespace {

std::string xml_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const char* byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

std::string file_header(const char* type, VtkEncoding encoding) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"";
  out += type;
  out += "\" version=\"1.0\" byte_order=\"";
  out += byte_order();
  out += "\" header_type=\"UInt64\"";
  if (encoding == VtkEncoding::kZlibBinary) out += " compressor=\"vtkZLibDataCompressor\"";
  out += ">\n";
  return out;
}

// VTK's default block size for compressed data.
constexpr size_t kCompressedBlockBytes = 32768;
// Z_BEST_SPEED: the fields of a large lattice compress about as well as at
// zlib's default level (they are mostly runs of equal values) in a fraction of
// the time, and every frame is compressed while the run waits.
constexpr int kZlibLevel = 1;

void append_uint64(std::string& out, uint64_t value) {
  char bytes[sizeof value];
  std::memcpy(bytes, &value, sizeof value);
  out.append(bytes, sizeof bytes);
}

// Standard base64 (RFC 4648) with '=' padding, as VTK's readers decode it.
void append_base64(std::string& out, const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  out.reserve(out.size() + (bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const uint32_t v = static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16 |
                       static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8 |
                       static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 2]));
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const size_t left = bytes.size() - i;
  if (left == 0) return;
  uint32_t v = static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
  if (left == 2) v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
  out += kAlphabet[v >> 18];
  out += kAlphabet[(v >> 12) & 63];
  out += left == 2 ? kAlphabet[(v >> 6) & 63] : '=';
  out += '=';
}

// One compressed array as vtkZLibDataCompressor lays it out (see the
// encoding notes in vtk.h): the header and the zlib streams, each
// base64-encoded on its own, as VTK's writer does.
void append_compressed(std::string& out, const char* data, size_t size) {
  const size_t full = size / kCompressedBlockBytes;
  const size_t last = size % kCompressedBlockBytes;
  const size_t blocks = full + (last ? 1 : 0);
  std::string header;
  append_uint64(header, blocks);
  append_uint64(header, kCompressedBlockBytes);
  append_uint64(header, last);
  std::string streams, buffer;
  for (size_t b = 0; b < blocks; ++b) {
    const size_t piece = (b == full) ? last : kCompressedBlockBytes;
    uLongf compressed = compressBound(static_cast<uLong>(piece));
    buffer.resize(compressed);
    const int status = compress2(reinterpret_cast<Bytef*>(buffer.data()), &compressed,
                                 reinterpret_cast<const Bytef*>(data + b * kCompressedBlockBytes),
                                 static_cast<uLong>(piece), kZlibLevel);
    if (status != Z_OK)
      throw std::runtime_error("zlib compress2 failed: " + std::to_string(status));
    streams.append(buffer.data(), compressed);
    append_uint64(header, compressed);
  }
  append_base64(out, header);
  append_base64(out, streams);
}

std::string joined_strings(const std::vector<std::string>& strings) {
  std::string bytes;
  for (const auto& s : strings) {
    bytes += s;
    bytes += '\0';
  }
  return bytes;
}

// Emits DataArray elements, their values inline: as text (ASCII) or as
// base64 binary.
class DataArrayWriter {
 public:
  explicit DataArrayWriter(VtkEncoding encoding) : encoding_(encoding) {}

  // field: a FieldData array, which names its tuple count.
  void write(std::string& out, const VtkArray& array, const std::string& indent,
             bool field = false) {
    out += indent;
    out += "<DataArray type=\"";
    out += array.vtk_type();
    out += '"';
    if (!array.name.empty()) {
      out += " Name=\"";
      out += xml_escape(array.name);
      out += '"';
    }
    out += " NumberOfComponents=\"" + std::to_string(array.components) + '"';
    if (field) out += " NumberOfTuples=\"" + std::to_string(array.tuples()) + '"';
    if (encoding_ != VtkEncoding::kAscii) {
      out += " format=\"binary\">\n";
      out += indent;
      out += "  ";
      if (array.is_string()) {
        const std::string bytes = joined_strings(array.strings);
        append_block(out, bytes.data(), bytes.size());
      } else {
        std::visit(
            [&](const auto& v) {
              append_block(out, reinterpret_cast<const char*>(v.data()),
                           v.size() * sizeof(typename std::decay_t<decltype(v)>::value_type));
            },
            array.values);
      }
      out += '\n';
      out += indent;
      out += "</DataArray>\n";
    } else {
      out += " format=\"ascii\">\n";
      if (array.is_string()) {
        // VTK's ASCII form of a string array: each byte as a number, each
        // string closed by a 0.
        std::vector<int32_t> codes;
        for (const unsigned char c : joined_strings(array.strings)) codes.push_back(c);
        append_ascii(out, codes, indent + "  ");
      } else {
        std::visit([&](const auto& v) { append_ascii(out, v, indent + "  "); }, array.values);
      }
      out += indent;
      out += "</DataArray>\n";
    }
  }

  static void finish(std::string& out) { out += "</VTKFile>\n"; }

 private:
  void append_block(std::string& out, const char* data, size_t bytes) const {
    if (encoding_ == VtkEncoding::kZlibBinary) {
      append_compressed(out, data, bytes);
      return;
    }
    // Uncompressed: the byte count and the values in one base64 run.
    std::string block;
    append_uint64(block, bytes);
    if (bytes) block.append(data, bytes);
    append_base64(out, block);
  }

  template <typename T>
  static void append_ascii(std::string& out, const std::vector<T>& values,
                           const std::string& indent) {
    constexpr size_t kPerLine = 12;
    for (size_t i = 0; i < values.size(); ++i) {
      if (i % kPerLine == 0) {
        if (i) out += '\n';
        out += indent;
      } else {
        out += ' ';
      }
      if constexpr (std::is_same_v<T, float> || std::is_same_v<T, double>)
        append_number(out, values[i]);
      else
        append_number(out, static_cast<int64_t>(values[i]));
    }
    if (!values.empty()) out += '\n';
  }

  VtkEncoding encoding_;
};

std::string triple(const std::array<double, 3>& v) {
  std::string out;
  for (int i = 0; i < 3; ++i) {
    if (i) out += ' ';
    append_number(out, v[static_cast<size_t>(i)]);
  }
  return out;
}

void write_field_data(std::string& out, const VtkFieldData& field_data, DataArrayWriter& writer,
                      const std::string& indent) {
  if (field_data.empty()) return;
  out += indent + "<FieldData>\n";
  for (const auto& array : field_data.arrays()) writer.write(out, array, indent + "  ", true);
  out += indent + "</FieldData>\n";
}

}  // namespace

// -------------------------------------------------------------- ImageData

namespace {
size_t cell_count(const std::array<int, 3>& cells) {
  for (const int n : cells)
    if (n < 1) throw std::invalid_argument("VtkImageData: every dimension needs >= 1 cell");
  return static_cast<size_t>(cells[0]) * static_cast<size_t>(cells[1]) *
         static_cast<size_t>(cells[2]);
}
size_t point_count(const std::array<int, 3>& cells) {
  cell_count(cells);
  const size_t z_points = cells[2] == 1 ? 1 : static_cast<size_t>(cells[2]) + 1;
  return (static_cast<size_t>(cells[0]) + 1) * (static_cast<size_t>(cells[1]) + 1) * z_points;
}
}  // namespace

VtkImageData::VtkImageData(std::array<int, 3> cells, std::array<double, 3> origin,
                           std::array<double, 3> spacing)
    : cells_(cells),
      origin_(origin),
      spacing_(spacing),
      cell_data_(cell_count(cells)),
      point_data_(point_count(cells)) {}

std::string VtkImageData::to_string(VtkEncoding encoding) const {
  const int z_points = cells_[2] == 1 ? 0 : cells_[2];
  const std::string extent = "0 " + std::to_string(cells_[0]) + " 0 " + std::to_string(cells_[1]) +
                             " 0 " + std::to_string(z_points);
  std::string out = file_header("ImageData", encoding);
  out += "  <ImageData WholeExtent=\"" + extent + "\" Origin=\"" + triple(origin_) +
         "\" Spacing=\"" + triple(spacing_) + "\">\n";
  DataArrayWriter writer(encoding);
  write_field_data(out, field_data_, writer, "    ");
  out += "    <Piece Extent=\"" + extent + "\">\n";
  if (!point_data_.arrays().empty()) {
    out += "      <PointData>\n";
    for (const auto& array : point_data_.arrays()) writer.write(out, array, "        ");
    out += "      </PointData>\n";
  }
  out += "      <CellData>\n";
  for (const auto& array : cell_data_.arrays()) writer.write(out, array, "        ");
  out += "      </CellData>\n    </Piece>\n  </ImageData>\n";
  writer.finish(out);
  return out;
}

bool VtkImageData::write(const std::string& path, VtkEncoding encoding, std::string* error) const {
  return write_file_atomic(path, to_string(encoding), error);
}

// --------------------------------------------------------------- PolyData

VtkPolyData::VtkPolyData(std::span<const double> x, std::span<const double> y,
                         std::span<const double> z)
    : point_data_(x.size()) {
  if (y.size() != x.size() || (!z.empty() && z.size() != x.size()))
    throw std::invalid_argument("VtkPolyData: coordinate arrays differ in length");
  coordinates_.resize(3 * x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    coordinates_[3 * i] = x[i];
    coordinates_[3 * i + 1] = y[i];
    coordinates_[3 * i + 2] = z.empty() ? 0.0 : z[i];
  }
}

std::string VtkPolyData::to_string(VtkEncoding encoding) const {
  const size_t n = points();
  const std::string count = std::to_string(n);
  std::string out = file_header("PolyData", encoding);
  out += "  <PolyData>\n";
  DataArrayWriter writer(encoding);
  write_field_data(out, field_data_, writer, "    ");
  out += "    <Piece NumberOfPoints=\"" + count + "\" NumberOfVerts=\"" + count +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "      <PointData>\n";
  for (const auto& array : point_data_.arrays()) writer.write(out, array, "        ");
  out += "      </PointData>\n";

  VtkArray points_array;
  points_array.name = "Points";
  points_array.components = 3;
  points_array.values = coordinates_;
  out += "      <Points>\n";
  writer.write(out, points_array, "        ");
  out += "      </Points>\n";

  // One vertex cell per point: connectivity i, offsets i + 1.
  std::vector<int64_t> connectivity(n), offsets(n);
  for (size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<int64_t>(i);
    offsets[i] = static_cast<int64_t>(i + 1);
  }
  VtkArray connectivity_array{"connectivity", 1, std::move(connectivity), {}};
  VtkArray offsets_array{"offsets", 1, std::move(offsets), {}};
  out += "      <Verts>\n";
  writer.write(out, connectivity_array, "        ");
  writer.write(out, offsets_array, "        ");
  out += "      </Verts>\n";
  out += "    </Piece>\n  </PolyData>\n";
  writer.finish(out);
  return out;
}

bool VtkPolyData::write(const std::string& path, VtkEncoding encoding, std::string* error) const {
  return write_file_atomic(path, to_string(encoding), error);
}

// -------------------------------------------------------------------- PVD

PvdSeries::PvdSeries(std::string pvd_path) : pvd_path_(std::move(pvd_path)) {}

bool PvdSeries::add(double time, const std::string& dataset_path, std::string* error) {
  namespace fs = std::filesystem;
  // ParaView resolves a DataSet's file against the .pvd's own folder, so the
  // entry is the dataset's path from there, whether the two paths were given
  // absolute or relative to the working folder.
  std::string file = dataset_path;
  std::error_code failed;
  const fs::path dataset = fs::absolute(fs::path(dataset_path), failed).lexically_normal();
  const fs::path folder =
      fs::absolute(fs::path(pvd_path_), failed).lexically_normal().parent_path();
  if (!failed) {
    const fs::path relative = dataset.lexically_relative(folder);
    if (!relative.empty()) file = relative.generic_string();
  }
  entries_.push_back({time, file});
  if (!write_file_atomic(pvd_path_, to_string(), error)) {
    // Keep memory in step with the file on disk, so a retry rewrites the same
    // set plus the new frame.
    entries_.pop_back();
    return false;
  }
  return true;
}

std::string PvdSeries::to_string() const {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"";
  out += byte_order();
  out += "\">\n  <Collection>\n";
  for (const auto& entry : entries_) {
    out += "    <DataSet timestep=\"";
    append_number(out, entry.time);
    out += "\" group=\"\" part=\"0\" file=\"" + xml_escape(entry.file) + "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace cosim::io
