// The single settling grain of scenes/settling/settling_grain.pbtxt at 10
// cells per diameter, run in process through the lockstep orchestrator, for
// test_settling.cpp (the validation) and test_settling_regression.cpp.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "in_process_participant.h"
#include "lockstep.h"
#include "scene_loader.h"

namespace cosim::settling_test {

struct SettlingRun {
  int exit_code = -1;
  std::vector<double> t, u;  // s; downward grain speed, m/s, at every probe row
  std::string summary;       // summary.json
};

inline SettlingRun run_settling(double end, double interval, const std::string& folder_name) {
  namespace fs = std::filesystem;
  const std::string scene = std::string(COSIM_SOURCE_DIR) + "/scenes/settling/settling_grain.pbtxt";
  const auto loaded = load_scene(
      scene, {"fluid.resolution.cells_per_reference=10", "run.end.seconds=" + std::to_string(end),
              "outputs.probe_interval.seconds=" + std::to_string(interval)});
  // The process id keeps runs of the same test from other build folders on
  // this machine (they share the temporary folder) out of each other's way.
  const fs::path folder =
      fs::temp_directory_path() / (folder_name + "_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  RunOptions options{folder.string(), false};
  auto participants = make_in_process_participants(loaded, options.output_folder);
  SettlingRun run;
  run.exit_code = run_scene(loaded, participants, options);

  // probes.csv: the units line, then step,t,T,...,grains_mean_vy,...
  std::ifstream probes(folder / "probes.csv");
  std::string line;
  EXPECT_TRUE(std::getline(probes, line));
  EXPECT_EQ(line.rfind("# units: ", 0), 0u) << line;
  EXPECT_TRUE(std::getline(probes, line));
  int t_column = -1, vy_column = -1;
  {
    std::stringstream header(line);
    std::string name;
    for (int i = 0; std::getline(header, name, ','); ++i) {
      if (name == "t") t_column = i;
      if (name == "grains_mean_vy") vy_column = i;
    }
  }
  EXPECT_GE(t_column, 0);
  EXPECT_GE(vy_column, 0);
  while (std::getline(probes, line)) {
    std::stringstream row(line);
    std::string cell;
    for (int i = 0; std::getline(row, cell, ','); ++i) {
      if (i == t_column) run.t.push_back(std::stod(cell));
      if (i == vy_column) run.u.push_back(-std::stod(cell));  // downward speed
    }
  }
  std::ifstream in(folder / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  run.summary = text.str();
  fs::remove_all(folder);
  return run;
}

}  // namespace cosim::settling_test
