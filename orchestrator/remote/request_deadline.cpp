#include "request_deadline.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "input_limits.h"
#include "stability_guard.h"

namespace cosim::transport {

namespace {

std::chrono::milliseconds milliseconds_of(double seconds) {
  // Bounded so that an absurd estimate cannot overflow the clock arithmetic.
  const double bounded = std::min(seconds, 1e9);
  return std::chrono::milliseconds(static_cast<int64_t>(std::ceil(bounded * 1000)));
}

}  // namespace

RequestDeadlines request_deadlines(const LoadedScene& loaded, const char* role) {
  const scene::Scene& scene = loaded.scene;
  const DerivedParameters d = derive_parameters(loaded);
  double expected = 0;  // s, one step
  if (std::string(role) == "fluid") {
    double cells = 0;
    if (d.lattice) {
      cells = static_cast<double>(d.lattice->nx) * static_cast<double>(d.lattice->ny);
    } else if (scene.has_fluid()) {
      cells = scene.fluid().shallow_water_cells();
    }
    expected = cells * kSecondsPerCellUpdate;
  } else if (d.has_grains && d.smallest_radius > 0) {
    const double area = scene.domain().length() * scene.domain().height();
    const double grains =
        std::min(static_cast<double>(limits::kGrains),
                 std::ceil(area / (M_PI * d.smallest_radius * d.smallest_radius)));
    expected = std::max(1, d.dem_substeps) * grains * kSecondsPerGrainSubstep;
  }
  RequestDeadlines deadlines;
  deadlines.step =
      std::max(kDeadlineFloor, milliseconds_of(kDeadlineFactor * expected) + kDeadlineMargin);
  deadlines.other = milliseconds_of(kOtherDeadlineFactor *
                                    std::chrono::duration<double>(deadlines.step).count()) +
                    kOtherDeadlineMargin;
  return deadlines;
}

}  // namespace cosim::transport
