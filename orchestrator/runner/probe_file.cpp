#include "probe_file.h"

#include "bad_input.h"
#include "io/csv.h"
#include "io/number_format.h"

namespace cosim {

std::map<std::string, std::string> probe_column_units(const scene::Scene& scene) {
  std::map<std::string, std::string> units = {{"step", "1"},
                                              {"t", "s"},
                                              {"T", "1"},
                                              {"grains_front", "m"},
                                              {"grains_kinetic_energy", "J/m"},
                                              {"grains_mean_vx", "m/s"},
                                              {"grains_mean_vy", "m/s"}};
  for (const auto& probe : scene.outputs().probes()) {
    const std::string& name = probe.name();
    switch (probe.kind()) {
      case scene::FRONT_POSITION:
        units[name] = "m";
        units[name + "_Z"] = "1";
        break;
      case scene::WATER_DEPTH:
        units[name] = "m";
        units[name + "_H"] = "1";
        break;
      case scene::TOTAL_MASS:
        units[name] = "kg/m";
        break;
      case scene::MAX_VELOCITY:
        units[name] = "m/s";
        units[name + "_mach"] = "1";
        units[name + "_froude"] = "1";
        break;
      default:
        break;
    }
  }
  return units;
}

ProbeFile::ProbeFile(const std::string& path, std::map<std::string, std::string> units)
    : path_(path), out_(path), units_(std::move(units)) {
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
    std::vector<std::string> names = {"step", "t", "T"};
    for (const auto& c : columns) names.push_back(c.name());
    std::vector<std::string> units;
    for (const auto& name : names) {
      const auto it = units_.find(name);
      units.push_back(it == units_.end() ? "unknown" : it->second);
    }
    line = io::csv_units_line(names, units);
    line += "step,t,T";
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
