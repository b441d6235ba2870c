#include "probe_file.h"

#include "bad_input.h"
#include "io/number_format.h"

namespace cosim {

ProbeFile::ProbeFile(const std::string& path) : path_(path), out_(path) {
  if (!out_) throw RunFailure(path + ": cannot open for writing");
}

ProbeFile::ProbeFile(const std::string& path, uint64_t bytes, uint64_t rows, size_t columns)
    : path_(path),
      out_(path, std::ios::app),
      header_written_(rows > 0),
      column_count_(columns),
      bytes_(bytes),
      rows_(rows) {
  if (!out_) throw RunFailure(path + ": cannot open for appending");
}

void ProbeFile::write_row(int64_t step, double t, double T,
                          const std::vector<wire::ProbeValue>& columns) {
  std::string line;
  if (!header_written_) {
    line = "step,t,T";
    for (const auto& c : columns) line += "," + c.name();
    line += "\n";
    header_written_ = true;
    column_count_ = columns.size();
  }
  if (columns.size() != column_count_) {
    throw RunFailure(path_ + ": the probe columns changed during the run");
  }
  io::append_number(line, step);
  line += ',';
  io::append_number(line, t);
  line += ',';
  io::append_number(line, T);
  for (const auto& c : columns) {
    line += ',';
    io::append_number(line, c.value());
  }
  line += '\n';
  out_ << line;
  out_.flush();
  if (!out_) throw RunFailure(path_ + ": write failed");
  bytes_ += line.size();
  ++rows_;
}

}  // namespace cosim
