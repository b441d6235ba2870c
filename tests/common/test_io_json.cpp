// JSON and CSV writers: escaping per RFC 8259 section 7, and numbers that
// parse back to the same bits (shortest round-trip form of std::to_chars).
#include <unistd.h>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/csv.h"
#include "io/json.h"
#include "io/number_format.h"

using cosim::io::CsvTable;
using cosim::io::json_quote;
using cosim::io::JsonObject;

namespace {

std::vector<double> tricky_doubles() {
  return {0.1,
          1.0 / 3.0,
          2.0 / 3.0,
          -0.0,
          5e-324,  // smallest subnormal
          2.2250738585072014e-308,
          DBL_MAX,
          -DBL_MAX,
          std::numbers::pi,
          std::sqrt(2.0) * 1e22,
          9007199254740993.0,  // 2^53 + 1 rounds to 2^53
          123456789.123456789,
          1e-7,
          0.30000000000000004};
}

uint64_t bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

}  // namespace

TEST(Json, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(json_quote("plain"), "\"plain\"");
  EXPECT_EQ(json_quote("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(json_quote("tab\tnl\ncr\rbs\bff\f"), "\"tab\\tnl\\ncr\\rbs\\bff\\f\"");
  EXPECT_EQ(json_quote(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  EXPECT_EQ(json_quote(std::string("nul\0end", 7)), "\"nul\\u0000end\"");
  // UTF-8 passes through untouched ("h0 = 0.5 m" with a non-ASCII subscript).
  EXPECT_EQ(json_quote("h\xe2\x82\x80"), "\"h\xe2\x82\x80\"");
  EXPECT_EQ(json_quote("/"), "\"/\"");
}

TEST(Json, NumbersRoundTripBitForBit) {
  for (const double v : tricky_doubles()) {
    JsonObject o;
    o.set("v", v);
    const std::string text = o.dump(0);
    ASSERT_EQ(text.substr(0, 5), "{\"v\":");
    const std::string number = text.substr(5, text.size() - 6);
    const double parsed = std::strtod(number.c_str(), nullptr);
    EXPECT_EQ(bits(parsed), bits(v)) << number;
  }
}

TEST(Json, NestedObjectsArraysAndTypesInInsertionOrder) {
  JsonObject summary;
  summary.set("scene", "dam \"break\"");
  summary.set("steps", int64_t{1234567890123});
  summary.set("ok", true);
  summary.object("lattice").set("nx", 400).set("tau", 0.5125);
  const std::vector<double> drift = {0.0, 1e-15, -2.5};
  summary.set_numbers("drift", drift);
  const std::vector<std::string> names = {"front", "depth"};
  summary.set_strings("probes", names);
  summary.set_null("missing");
  summary.set("nan", std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(summary.dump(0),
            "{\"scene\":\"dam \\\"break\\\"\",\"steps\":1234567890123,\"ok\":true,"
            "\"lattice\":{\"nx\":400,\"tau\":0.5125},\"drift\":[0,1e-15,-2.5],"
            "\"probes\":[\"front\",\"depth\"],\"missing\":null,\"nan\":null}");

  // Setting a key again replaces its value in place.
  summary.set("steps", 7);
  summary.object("lattice").set("nx", 800);
  EXPECT_EQ(summary.size(), 8u);
  const std::string text = summary.dump(0);
  EXPECT_NE(text.find("\"steps\":7,"), std::string::npos);
  EXPECT_NE(text.find("\"lattice\":{\"nx\":800,\"tau\":0.5125}"), std::string::npos);
}

TEST(Json, EveryIntegerTypeIsWrittenExactly) {
  JsonObject o;
  o.set("size", size_t{18446744073709551u});
  o.set("negative", -7);
  o.set("short", static_cast<unsigned short>(65535));
  o.set("huge", uint64_t{18446744073709551615u});  // above INT64_MAX: the double 2^64
  o.set("flag", false);
  EXPECT_EQ(o.dump(0),
            "{\"size\":18446744073709551,\"negative\":-7,\"short\":65535,"
            "\"huge\":18446744073709551616,\"flag\":false}");
}

TEST(Json, PrettyPrintIndentsNestedObjects) {
  JsonObject o;
  o.set("a", 1);
  o.object("b").set("c", 2.5);
  o.object("empty");
  EXPECT_EQ(o.dump(2), "{\n  \"a\": 1,\n  \"b\": {\n    \"c\": 2.5\n  },\n  \"empty\": {}\n}\n");
}

TEST(Json, CopiesAreDeepAndSelfAssignmentOfAChildIsSafe) {
  JsonObject a;
  a.object("child").set("x", 1);
  JsonObject b = a;
  b.object("child").set("x", 2);
  EXPECT_EQ(a.dump(0), "{\"child\":{\"x\":1}}");
  EXPECT_EQ(b.dump(0), "{\"child\":{\"x\":2}}");
  a.set("copy", a.object("child"));
  EXPECT_EQ(a.dump(0), "{\"child\":{\"x\":1},\"copy\":{\"x\":1}}");
}

TEST(Csv, HeaderAndRowsWithRoundTripPrecision) {
  CsvTable table({"step", "t", "front"}, {"1", "s", "m"});
  const auto values = tricky_doubles();
  for (size_t i = 0; i + 2 < values.size(); i += 3)
    table.add_row({values[i], values[i + 1], values[i + 2]});
  table.add_row({1, std::numeric_limits<double>::infinity(), std::nan("")});
  const std::string text = table.to_string();

  std::istringstream in(text);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "# units: step=1,t=s,front=m");
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "step,t,front");
  size_t row = 0;
  while (std::getline(in, line)) {
    std::vector<double> parsed;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) parsed.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(parsed.size(), 3u) << line;
    if (row < values.size() / 3) {
      for (size_t c = 0; c < 3; ++c) EXPECT_EQ(bits(parsed[c]), bits(values[3 * row + c])) << line;
    } else {
      EXPECT_EQ(line, "1,inf,nan");
    }
    ++row;
  }
  EXPECT_EQ(row, table.rows());
}

TEST(Csv, RejectsRowsOfTheWrongWidthAndBadNames) {
  CsvTable table({"x", "h"}, {"m", "m"});
  EXPECT_THROW(table.add_row({1.0}), std::invalid_argument);
  EXPECT_THROW(table.add_row({1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"a,b"}, {"m"}), std::invalid_argument);
  EXPECT_THROW(CsvTable(std::vector<std::string>{}, {}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"x", "h"}, {"m"}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"x"}, {"m,s"}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"x"}, {""}), std::invalid_argument);
}

TEST(Csv, WritesAtomically) {
  namespace fs = std::filesystem;
  const fs::path folder =
      fs::temp_directory_path() / ("cosim_io_csv_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  CsvTable table({"x", "h"}, {"m", "m"});
  table.add_row({0.5, 0.25});
  std::string error;
  ASSERT_TRUE(table.write((folder / "surface.csv").string(), &error)) << error;
  std::ifstream in(folder / "surface.csv");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "# units: x=m,h=m\nx,h\n0.5,0.25\n");
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++files;
  EXPECT_EQ(files, 1u);
  fs::remove_all(folder);
}
