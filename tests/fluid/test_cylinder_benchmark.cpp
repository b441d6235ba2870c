// Fixed cylinder in a channel, Schaefer & Turek 2D-1, at 10 cells per
// diameter: the fast variant of test_cylinder_benchmark_long.cpp, which
// holds the drag within 3% at 20.
#include "test_cylinder_benchmark.h"

namespace cosim::fluid::cylinder_test {
namespace {

TEST(CylinderBenchmark, BothClosuresNearTheReferenceAtTenCellsPerDiameter) {
  const double interpolated =
      drag_coefficient(GrainBoundaryScheme::kInterpolatedBounceBack, 10) / kReferenceDrag;
  const double simple =
      drag_coefficient(GrainBoundaryScheme::kSimpleBounceBack, 10) / kReferenceDrag;
  // At half the resolution of the long test, against Schaefer & Turek's
  // C_D: measured +1.83% (interpolated) and +3.12% (simple, whose staircase
  // moves the wall by up to half a cell); within 4% and 6%.
  EXPECT_NEAR(interpolated, 1.0, 0.04);
  EXPECT_NEAR(simple, 1.0, 0.06);
}

}  // namespace
}  // namespace cosim::fluid::cylinder_test
