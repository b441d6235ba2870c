// The progress line fits the width it is given (80 columns when the terminal
// is not known): the bar, percentage, step, T and ETA always; the label
// shortened; diagnostics (then the rate) dropped from the last when they do
// not fit.
#include <gtest/gtest.h>

#include "progress.h"
#include "results_listing.h"

namespace {

cosim::ProgressLine long_run_line() {
  cosim::ProgressLine line;
  line.label = "collapse_spl07_gsd_narrow_with_a_very_long_name";
  line.step = 123456;
  line.total_steps = 987654;
  line.T = 12.345;
  line.steps_per_second = 12345;
  line.eta_seconds = 4000;
  line.diagnostics = {"Ma 0.123", "mass -1e-09", "KE 1.23e-03 J/m"};
  return line;
}

TEST(ProgressLine, FitsEveryWidthFromTwentyColumns) {
  for (int width = 20; width <= 200; ++width) {
    const std::string text = cosim::format_progress_line(long_run_line(), width);
    EXPECT_LE(static_cast<int>(text.size()), width) << text;
  }
}

TEST(ProgressLine, KeepsTheEssentialsAtEightyColumns) {
  const std::string text = cosim::format_progress_line(long_run_line(), 80);
  EXPECT_NE(text.find("12%"), std::string::npos) << text;
  EXPECT_NE(text.find("123456/987654"), std::string::npos) << text;
  EXPECT_NE(text.find("ETA 1:06:40"), std::string::npos) << text;
  EXPECT_NE(text.find("collapse_spl07_gs~"), std::string::npos) << text;
  // Whole items only: the first diagnostic fits, the last does not.
  EXPECT_NE(text.find("Ma 0.123"), std::string::npos) << text;
  EXPECT_EQ(text.find("KE"), std::string::npos) << text;
}

TEST(ProgressLine, WideTerminalsGetEveryDiagnostic) {
  const std::string text = cosim::format_progress_line(long_run_line(), 160);
  EXPECT_NE(text.find("collapse_spl07_gsd_narrow_with_a_very_long_name"), std::string::npos);
  EXPECT_NE(text.find("KE 1.23e-03 J/m"), std::string::npos) << text;
  EXPECT_NE(text.find("12345 steps/s"), std::string::npos) << text;
}

TEST(ResultsListing, BytesInDecimalUnits) {
  EXPECT_EQ(cosim::format_bytes(999), "999 B");
  EXPECT_EQ(cosim::format_bytes(1.35e9), "1.4 GB");
}

}  // namespace
