// Fixed cylinder in a channel, Schaefer & Turek 2D-1, at 20 cells per
// diameter, the required resolution (about 2 minutes on
// one loaded core per closure, hence the long label).
#include "test_cylinder_benchmark.h"

namespace cosim::fluid::cylinder_test {
namespace {

TEST(CylinderBenchmark, InterpolatedBounceBackMeetsSchaeferTurekDrag) {
  // Required: within 3% at 20 cells per diameter or more.
  EXPECT_NEAR(drag_coefficient(GrainBoundaryScheme::kInterpolatedBounceBack, 20) / kReferenceDrag,
              1.0, 0.03);
}

TEST(CylinderBenchmark, SimpleBounceBackDragAtTwentyCellsPerDiameter) {
  // The staircase moves the wall by up to half a cell; the issue asks for
  // its error to be reported (measured +1.9%). Bound: 5%.
  EXPECT_NEAR(drag_coefficient(GrainBoundaryScheme::kSimpleBounceBack, 20) / kReferenceDrag, 1.0,
              0.05);
}

}  // namespace
}  // namespace cosim::fluid::cylinder_test
