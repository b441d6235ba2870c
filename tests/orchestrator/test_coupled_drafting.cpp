// Two grains settling one above the other: the
// trailing grain falls in the leading one's wake, where the liquid already
// moves down, so it falls faster and catches up (drafting; Fortes, Joseph &
// Lundgren 1987). Qualitative: the gap closes, the trailing grain is the
// faster one while it does, the contact does not explode (overlap under 5%
// of a diameter), and the water mass is conserved within 1e-10 relative.
// The settling scene, narrowed to 12 d, at 8 cells per diameter, kappa =
// 0.75 (two fluid cells between the discs when they touch), in-process, with
// the force averaged over two steps: held (HOLD), the force on discs this
// small (3 cells of hydraulic radius) oscillates from step to step and the
// liquid next to them reaches 0.5 m/s within 0.01 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "in_process_participant.h"
#include "lockstep.h"
#include "scene_loader.h"

namespace fs = std::filesystem;

namespace {

struct PairTrack : cosim::RunObserver {
  std::vector<double> t, gap, v_lead, v_trail;
  double min_centre_distance = 1e9;
  void observe(const cosim::StepObservation& o) override {
    if (o.grain == nullptr || o.grain->bodies().y_size() != 2) return;
    const auto& b = o.grain->bodies();
    const double dx = b.x(1) - b.x(0), dy = b.y(1) - b.y(0);
    const double distance = std::sqrt(dx * dx + dy * dy);
    min_centre_distance = std::min(min_centre_distance, distance);
    t.push_back(o.t);
    gap.push_back(distance - b.radius(0) - b.radius(1));
    v_lead.push_back(b.vy(0));
    v_trail.push_back(b.vy(1));
  }
  void finished(const std::string&, const std::string&) override {}
};

TEST(CoupledDrafting, TrailingGrainCatchesUpWithoutExplodingOrLosingWater) {
  const auto loaded = cosim::load_scene(
      std::string(COSIM_SOURCE_DIR) + "/scenes/settling/settling_grain.pbtxt",
      {"grains.grain_file=two_grains.csv", "domain.length=0.012", "fluid.water[0].x1=0.012",
       "fluid.resolution.cells_per_reference=8", "coupling.hydraulic_radius_factor=0.75",
       "run.end.seconds=0.12", "coupling.force=AVERAGE_TWO_STEPS",
       "outputs.probe_interval.seconds=0.01"});
  const fs::path folder = fs::temp_directory_path() / "cosim_coupled_drafting";
  fs::remove_all(folder);
  PairTrack track;
  cosim::RunOptions options{folder.string(), false, &track};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  ASSERT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitDone);
  ASSERT_GT(track.t.size(), 100u);

  const double d = 1e-3;
  const double initial_gap = track.gap.front();
  const double closest_gap = *std::min_element(track.gap.begin(), track.gap.end());
  // Both fall; the trailing one is the faster once the gap has closed by a fifth.
  size_t halfway = 0;
  while (halfway + 1 < track.gap.size() && track.gap[halfway] > 0.8 * initial_gap) ++halfway;
  std::printf(
      "gap %.3f d -> %.3f d; closed by a fifth at t = %.4f s: v_lead %.4f, v_trail %.4f m/s; "
      "closest centres %.4f d\n",
      initial_gap / d, closest_gap / d, track.t[halfway], track.v_lead[halfway],
      track.v_trail[halfway], track.min_centre_distance / d);
  EXPECT_LT(closest_gap, 0.7 * initial_gap);  // the gap closes
  ASSERT_LT(halfway + 1, track.gap.size());
  EXPECT_LT(track.v_trail[halfway], track.v_lead[halfway]);  // vy < 0: faster down
  EXPECT_LT(track.v_lead[halfway], 0.0);
  EXPECT_GT(track.min_centre_distance, 0.95 * d);  // overlap under 5% of d

  std::ifstream in(folder / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  const std::string summary = text.str();
  const auto at = summary.find("\"relative_mass_drift\": ");
  ASSERT_NE(at, std::string::npos);
  const double drift = std::stod(summary.substr(at + 23));
  EXPECT_LT(std::abs(drift), 1e-10);
}

}  // namespace
