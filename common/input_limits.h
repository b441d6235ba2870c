// Ceilings on everything an input file or option can make the programs
// allocate, loop over or count. Each is far above any scene this product can
// run on one machine (the memory guard refuses long before), and low enough
// that sizes, steps and indexes computed from them fit 64-bit integers and
// doubles exactly. A value above a ceiling is refused before anything is
// allocated.
#pragma once

#include <cstdint>

namespace cosim::limits {

// Scene files are hand-written text; a larger file is a mistake.
inline constexpr std::uint64_t kSceneFileBytes = 16ull << 20;
// Grain files: 10 million grains at about 60 bytes a row.
inline constexpr std::uint64_t kGrainFileBytes = 1ull << 30;
inline constexpr std::int64_t kGrains = 10'000'000;
// Lattice cells along one side, and in all (the memory guard refuses far
// below the latter: 1e10 cells are more than a terabyte).
inline constexpr double kCellsPerSide = 1 << 30;
inline constexpr double kCells = 1e10;
// Shallow-water cells.
inline constexpr std::int64_t kShallowWaterCells = 100'000'000;
// Time steps of one run (fluid steps or DEM steps): a million per second of
// wall time would still take 12 days.
inline constexpr double kSteps = 1e12;
// Any time in a scene (its end, an interval, an output time), in seconds:
// about four months of physical time, far beyond any laboratory flow.
inline constexpr double kRunSeconds = 1e7;
// Entries of one repeated field (water boxes, probes, output times).
inline constexpr int kRepeatedEntries = 100'000;
// Any string field; names that become file or column names are shorter.
inline constexpr std::uint64_t kStringBytes = 4096;
inline constexpr std::uint64_t kNameBytes = 128;

}  // namespace cosim::limits
