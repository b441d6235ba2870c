// The evolving state of the free-surface engine, and its bytes for
// checkpoints (common/io/state_bytes.h writes and reads them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/state_bytes.h"
#include "lattice/lattice.h"
#include "particle_coupling/grain_coupling.h"

namespace cosim::fluid {

struct StepCounters {
  int64_t steps = 0;
  double boundary_inflow = 0;  // net mass in through inlet and outlet so far
  double peak_speed = 0;       // of the last step
  int64_t active_cells = 0;    // cells updated in the last step
  int64_t total_updates = 0;
  bool finite = true;
};

template <typename Real>
struct EngineState {
  EngineState(int nx, int ny, bool periodic_x, bool periodic_y)
      : lattice(nx, ny, periodic_x, periodic_y), conversion_marks(lattice.cells, 0) {
    grains.previous_owner.assign(lattice.cells, -1);
  }

  Lattice<Real> lattice;
  std::vector<uint8_t> conversion_marks;  // per node, always zero between steps
  // Excess mass of the free surface not yet placed, plus what covering and
  // refilling grain cells and the grains' wall terms moved.
  double ledger = 0;
  StepCounters counters;
  GrainCoupling grains;
};

// THE list of checkpointed state, walked by both save and restore (add new
// state here, nowhere else). Not in it: what the config fixes (sizes,
// offsets, relaxation, ghosts, inlet profile) and the per-step scratch
// rebuilt at the start of every step (active tiles, their outputs, the
// changed-cell list).
template <typename State, typename Visit>
void visit_engine_state(State& state, Visit&& visit) {
  auto& lattice = state.lattice;
  visit(lattice.f);
  visit(lattice.fill[0]);
  visit(lattice.fill[1]);
  visit(lattice.mass);
  visit(lattice.node);
  visit(state.conversion_marks);
  visit(lattice.tile_liquid);
  visit(lattice.cur);
  visit(state.counters.steps);
  visit(state.ledger);
  visit(state.counters.boundary_inflow);
  visit(state.counters.peak_speed);
  visit(state.counters.active_cells);
  visit(state.counters.total_updates);
  visit(state.counters.finite);
  visit(lattice.owner);
  visit(state.grains.grain_cells);
  visit(state.grains.grains);
  visit(state.grains.pending_loads);
  visit(state.grains.loads);
  visit(state.grains.wall_mass);
}

// "LBM2": one copy of the distributions, streamed in place (an "LBM1"
// state held two buffers).
inline constexpr uint32_t kLbmCheckpointMagic = 0x324d424c;

template <typename Real>
std::string save_engine_state(const EngineState<Real>& state) {
  io::StateWriter out;
  out.put(kLbmCheckpointMagic);
  out.put(static_cast<uint32_t>(sizeof(Real)));
  out.put(static_cast<int32_t>(state.lattice.nx));
  out.put(static_cast<int32_t>(state.lattice.ny));
  visit_engine_state(state, [&out](const auto& member) { out.put(member); });
  return out.take();
}

// Throws std::invalid_argument for bytes of another lattice or precision.
template <typename Real>
void restore_engine_state(EngineState<Real>& state, const std::string& bytes) {
  const Lattice<Real>& lattice = state.lattice;
  io::StateReader in(bytes, "LBM restore_state");
  if (in.get<uint32_t>() != kLbmCheckpointMagic) in.fail("not an LBM");
  if (in.get<uint32_t>() != sizeof(Real)) in.fail("another storage precision's");
  if (in.get<int32_t>() != lattice.nx || in.get<int32_t>() != lattice.ny)
    in.fail("another lattice size's");
  // Fixed-size arrays must come back with the sizes the config gave them.
  const size_t f_size = lattice.f.size(), fill_size = lattice.fill[0].size(),
               tiles = lattice.tile_liquid.size();
  visit_engine_state(state, [&in](auto& member) { in.get(member); });
  if (!in.done()) in.fail("trailing bytes in the");
  if (lattice.f.size() != f_size || lattice.fill[0].size() != fill_size ||
      lattice.fill[1].size() != fill_size || lattice.mass.size() != fill_size ||
      lattice.node.size() != fill_size || state.conversion_marks.size() != fill_size ||
      lattice.owner.size() != fill_size || lattice.tile_liquid.size() != tiles ||
      (lattice.cur != 0 && lattice.cur != 1)) {
    in.fail("inconsistent");
  }
}

}  // namespace cosim::fluid
