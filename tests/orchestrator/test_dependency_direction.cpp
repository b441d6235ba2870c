// Which room may include which, checked on the sources: the services reach
// the orchestrator only over the wire, the transport knows neither side, and
// the coupling library knows no engine, no service core and no ZeroMQ, and the
// engines know no scene, guard or wire. The
// link lines say the same (CMake); this catches an include that a transitive
// include directory would let through.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = COSIM_SOURCE_DIR;

bool is_source(const fs::path& path) {
  return path.extension() == ".h" || path.extension() == ".cpp";
}

std::vector<fs::path> sources_under(const std::vector<std::string>& folders) {
  std::vector<fs::path> sources;
  for (const auto& folder : folders) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / folder)) {
      if (entry.is_regular_file() && is_source(entry.path())) sources.push_back(entry.path());
    }
  }
  return sources;
}

std::set<std::string> header_names(const std::vector<fs::path>& sources) {
  std::set<std::string> names;
  for (const auto& source : sources) {
    if (source.extension() == ".h") names.insert(source.filename().string());
  }
  return names;
}

// Headers found only in `forbidden`: a name that also exists elsewhere in the
// tree (outside `forbidden`) is not attributed to the forbidden rooms.
std::set<std::string> only_in(const std::vector<std::string>& forbidden,
                              const std::vector<std::string>& elsewhere) {
  const auto forbidden_sources = sources_under(forbidden);
  std::vector<fs::path> elsewhere_sources;
  for (const auto& source : sources_under(elsewhere)) {
    bool inside = false;
    for (const auto& other : forbidden_sources) inside = inside || other == source;
    if (!inside) elsewhere_sources.push_back(source);
  }
  const auto elsewhere_names = header_names(elsewhere_sources);
  std::set<std::string> names;
  for (const auto& name : header_names(forbidden_sources)) {
    if (elsewhere_names.count(name) == 0) names.insert(name);
  }
  return names;
}

// "file: #include X" for every include of a forbidden header (or of ZeroMQ,
// when `no_zmq`) in the sources under `folders`.
std::vector<std::string> offending_includes(const std::vector<std::string>& folders,
                                            const std::set<std::string>& forbidden, bool no_zmq) {
  static const std::regex include(R"(^\s*#\s*include\s*["<]([^">]+)[">])");
  std::vector<std::string> offending;
  for (const auto& source : sources_under(folders)) {
    std::ifstream in(source);
    std::string line;
    while (std::getline(in, line)) {
      std::smatch match;
      if (!std::regex_search(line, match, include)) continue;
      const std::string name = fs::path(match[1].str()).filename().string();
      if (forbidden.count(name) > 0 || (no_zmq && name.rfind("zmq", 0) == 0)) {
        offending.push_back(fs::relative(source, kRoot).string() + ": " + line);
      }
    }
  }
  return offending;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += "\n  " + line;
  return text;
}

}  // namespace

TEST(DependencyDirection, TheServicesIncludeNothingOfTheOrchestrator) {
  const auto orchestrator = only_in({"orchestrator"}, {"common", "fluid_service", "grain_service"});
  ASSERT_GT(orchestrator.count("lockstep.h"), 0u);
  const auto offending =
      offending_includes({"fluid_service", "grain_service"}, orchestrator, false);
  EXPECT_TRUE(offending.empty()) << joined(offending);
}

TEST(DependencyDirection, TheTransportKnowsNeitherSide) {
  const auto sides = only_in({"orchestrator", "fluid_service", "grain_service"}, {"common"});
  ASSERT_GT(sides.count("fluid_service_core.h"), 0u);
  const auto offending = offending_includes({"common/transport"}, sides, false);
  EXPECT_TRUE(offending.empty()) << joined(offending);
}

TEST(DependencyDirection, TheCouplingLibraryKnowsNoEngineServiceOrWire) {
  const auto forbidden =
      only_in({"fluid_service", "grain_service", "common/transport", "orchestrator/in_process",
               "orchestrator/remote", "orchestrator/monitor"},
              {"orchestrator/coupling", "orchestrator/runner", "common"});
  ASSERT_GT(forbidden.count("serve.h"), 0u);
  ASSERT_GT(forbidden.count("in_process_participant.h"), 0u);
  auto offending =
      offending_includes({"orchestrator/coupling", "orchestrator/runner"}, forbidden, true);
  // The cores' interface is for the programs that compose a run.
  for (const auto& line : offending_includes({"orchestrator/coupling", "orchestrator/runner"},
                                             {"service_core.h"}, false)) {
    offending.push_back(line);
  }
  EXPECT_TRUE(offending.empty()) << joined(offending);
}

TEST(DependencyDirection, EnginesKnowNoSceneGuardOrWire) {
  // Engines take their parameters as values: the scene schema, its loader,
  // the SI units built from it and the stability guard belong to the adapters.
  const std::set<std::string> forbidden = {"scene.pb.h", "scene_loader.h", "units.h",
                                           "stability_guard.h", "cosim.pb.h"};
  const auto offending =
      offending_includes({"fluid_service/engine", "grain_service/engine"}, forbidden, true);
  EXPECT_TRUE(offending.empty()) << joined(offending);
}

TEST(DependencyDirection, OnlyTheDecomposedFluidAndTheLammpsRanksIncludeMpi) {
  // MPI stays in the targets of its own (cosim_fluid_mpi, cosim_grain_lammps),
  // so that the single-process engines, models, services and the
  // orchestrator build and run without it. The slab planner, which `cosim
  // check` uses, is MPI-free although it lives beside the decomposed engine.
  const std::set<std::string> allowed = {"fluid_service/engine/decomposition/decomposed_lbm.h",
                                         "fluid_service/engine/decomposition/decomposed_lbm.cpp",
                                         "grain_service/engine/lammps/lammps_ranks.cpp"};
  std::vector<std::string> offending;
  for (const auto& line :
       offending_includes({"common", "fluid_service", "grain_service", "orchestrator", "client"},
                          {"mpi.h"}, false)) {
    if (allowed.count(line.substr(0, line.find(':'))) == 0) offending.push_back(line);
  }
  EXPECT_TRUE(offending.empty()) << joined(offending);
}
