// Writers for ParaView's XML formats: ImageData (.vti) fields, PolyData (.vtp)
// point sets such as discs, and a PVD collection (.pvd) of time frames.
//
// Encodings:
//  - kZlibBinary (default): as ParaView writes with its data mode "Binary"
//    (vtkZLibDataCompressor, header_type UInt64): every DataArray holds its
//    values inline (format="binary") as the header [number of blocks,
//    uncompressed block size (32 KiB), uncompressed size of the last partial
//    block or 0, compressed size of each block], all UInt64, then the zlib
//    streams of each 32 KiB piece of the values; the header and the streams
//    are base64-encoded each on its own.
//  - kUncompressedBinary: the same uncompressed: a UInt64 byte count then the
//    values in the machine's byte order (byte_order), base64-encoded
//    together.
//    Both are well-formed XML. No <AppendedData> section: the expat of a
//    current Debian 12 (2.5.0-1+deb12u2, with reparse deferral) makes VTK
//    9.2's readers, Debian's ParaView 5.11 among them, refuse appended data,
//    raw or base64 ("not well-formed (invalid token)"), while they read
//    inline binary. Base64 costs a third more bytes than raw appended data.
//  - kAscii: values inline as text with round-trip precision; larger, for
//    debugging and for tools that parse the XML.
//
// Every file is written atomically (io/atomic_file.h).
//
// Vectors always have 3 components (ParaView's Glyph and Stream Tracer want
// that); for a 2D field pass no z and it is written as zeros.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace cosim::io {

enum class VtkEncoding { kZlibBinary, kUncompressedBinary, kAscii };

// A named array of tuples, stored interleaved (x0 y0 z0 x1 y1 z1 ...).
struct VtkArray {
  std::string name;
  int components = 1;
  std::variant<std::vector<float>, std::vector<double>, std::vector<uint8_t>, std::vector<int32_t>,
               std::vector<int64_t>>
      values;

  // Used only by FieldData string arrays (type String), which hold these
  // instead of numbers: each written as its bytes and a terminating NUL.
  std::vector<std::string> strings;

  size_t value_count() const;
  size_t tuples() const { return value_count() / static_cast<size_t>(components); }
  const char* vtk_type() const;  // "Float32", "Float64", "UInt8", "Int32", "Int64", "String"
  bool is_string() const { return !strings.empty(); }
};

// FieldData: arrays that belong to the whole dataset rather than to its
// points or cells (the frame's time, step, scene, units). ParaView lists them
// in the Information panel and in a spreadsheet view of Field Data; its
// Annotate Time filter shows TIME.
class VtkFieldData {
 public:
  // Each throws std::invalid_argument if the name is empty or already used,
  // or (strings) if there are no values.
  void add_number(const std::string& name, double value);
  void add_integer(const std::string& name, int64_t value);
  void add_strings(const std::string& name, std::vector<std::string> values);

  const std::vector<VtkArray>& arrays() const { return arrays_; }
  bool empty() const { return arrays_.empty(); }

 private:
  void check_new(const std::string& name) const;
  std::vector<VtkArray> arrays_;
};

// A set of named arrays that all have the same number of tuples.
class VtkArraySet {
 public:
  explicit VtkArraySet(size_t tuples) : tuples_(tuples) {}

  // Each throws std::invalid_argument if the size is not the set's tuple count
  // or the name is empty or already used.
  void add_scalars(const std::string& name, std::span<const double> values);
  void add_scalars(const std::string& name, std::span<const float> values);
  void add_scalars(const std::string& name, std::span<const uint8_t> values);
  void add_scalars(const std::string& name, std::span<const int32_t> values);
  void add_vectors(const std::string& name, std::span<const double> x, std::span<const double> y,
                   std::span<const double> z = {});
  void add_vectors(const std::string& name, std::span<const float> x, std::span<const float> y,
                   std::span<const float> z = {});

  size_t tuples() const { return tuples_; }
  const std::vector<VtkArray>& arrays() const { return arrays_; }

 private:
  void check_new(const std::string& name, size_t size) const;
  size_t tuples_;
  std::vector<VtkArray> arrays_;
};

// What every frame of a run carries in its FieldData: TIME and TimeValue (the
// physical time in s; VTK's XML readers take a file's time from TimeValue), T
// (non-dimensional time), step (the coupling step), scene (its name) and units
// ("name=unit" for each array of the file, "1" for a pure number).
struct VtkFrameStamp {
  double time_s = 0;
  double time_nondimensional = 0;
  int64_t step = 0;
  std::string scene;
};
void add_frame_stamp(VtkFieldData& field_data, const VtkFrameStamp& stamp,
                     std::vector<std::string> units);

// A uniform grid of cells with cell data and point data. Extents are in
// cells; origin is the corner of the first cell and spacing the cell size, in
// metres. A grid with one cell along z is written flat (point extent 0 0 in z),
// so 2D fields open as a plane. Point data has one tuple per grid point,
// (nx + 1)(ny + 1) for a flat grid, x fastest.
class VtkImageData {
 public:
  VtkImageData(std::array<int, 3> cells, std::array<double, 3> origin,
               std::array<double, 3> spacing);

  VtkArraySet& cell_data() { return cell_data_; }
  const VtkArraySet& cell_data() const { return cell_data_; }
  VtkArraySet& point_data() { return point_data_; }
  const VtkArraySet& point_data() const { return point_data_; }
  VtkFieldData& field_data() { return field_data_; }
  const VtkFieldData& field_data() const { return field_data_; }
  std::array<int, 3> cells() const { return cells_; }

  std::string to_string(VtkEncoding encoding = VtkEncoding::kZlibBinary) const;
  bool write(const std::string& path, VtkEncoding encoding = VtkEncoding::kZlibBinary,
             std::string* error = nullptr) const;

 private:
  std::array<int, 3> cells_;
  std::array<double, 3> origin_;
  std::array<double, 3> spacing_;
  VtkArraySet cell_data_;
  VtkArraySet point_data_;
  VtkFieldData field_data_;
};

// Points with point data, each point also a vertex cell so that ParaView draws
// it without a filter. For discs add a "radius" scalar array and use
// Glyph (sphere, scale by radius) or Point Gaussian.
class VtkPolyData {
 public:
  // z empty means z = 0. Throws std::invalid_argument on mismatched sizes.
  VtkPolyData(std::span<const double> x, std::span<const double> y, std::span<const double> z = {});

  VtkArraySet& point_data() { return point_data_; }
  const VtkArraySet& point_data() const { return point_data_; }
  VtkFieldData& field_data() { return field_data_; }
  const VtkFieldData& field_data() const { return field_data_; }
  size_t points() const { return point_data_.tuples(); }

  std::string to_string(VtkEncoding encoding = VtkEncoding::kZlibBinary) const;
  bool write(const std::string& path, VtkEncoding encoding = VtkEncoding::kZlibBinary,
             std::string* error = nullptr) const;

 private:
  std::vector<double> coordinates_;  // interleaved x y z
  VtkArraySet point_data_;
  VtkFieldData field_data_;
};

// A time series of data files. Each add() rewrites the .pvd atomically, so a
// run that stops part-way leaves a readable series of the frames written so
// far. Dataset paths are stored relative to the .pvd's folder: pass them
// relative to it, or absolute (they are then made relative).
class PvdSeries {
 public:
  explicit PvdSeries(std::string pvd_path);

  struct Entry {
    double time = 0;
    std::string file;
  };

  bool add(double time, const std::string& dataset_path, std::string* error = nullptr);
  const std::vector<Entry>& entries() const { return entries_; }
  const std::string& path() const { return pvd_path_; }
  std::string to_string() const;

 private:
  std::string pvd_path_;
  std::vector<Entry> entries_;
};

}  // namespace cosim::io
