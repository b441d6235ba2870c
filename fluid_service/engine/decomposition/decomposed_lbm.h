// The free-surface engine's lattice decomposed into slabs along x
// (slab_plan.h), one per MPI rank: each rank holds its slab with a ghost
// column at every edge another slab owns, and every step exchanges what the
// in-place sweep reads and writes across those edges (lattice/halo.h), so
// that each cell is updated from the same values, in the same arithmetic,
// as in the single-process engine: the distributions are bit-identical
// whatever the rank count.
//
// So far the bulk and the walls: liquid-filled lattices with obstacles,
// walls, inlet and outlet, periodic edges (along x the last slab and the
// first are neighbours). A free surface (interface cells, conversions and
// their neighbourhoods across an edge, excess mass handed across) and grains
// are refused at initialisation (docs/scaling.md says what they need).
//
// The only fluid code that links MPI (target cosim_fluid_mpi).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "decomposition/slab_plan.h"
#include "free_surface_lbm.h"

namespace cosim::fluid::decomposition {

// What this rank's halo exchange moved so far.
struct HaloTraffic {
  int64_t bytes_sent = 0;
  int64_t messages_sent = 0;
  double seconds = 0;  // wall time in the exchanges (packing included)
};

class DecomposedLbm {
 public:
  virtual ~DecomposedLbm() = default;

  // Collective. fill and obstacle are the whole lattice's (as
  // LbmEngine::initialise takes them); each rank takes its slab. Throws
  // std::invalid_argument for a cell that is neither liquid (fill 1) nor an
  // obstacle.
  virtual void initialise(const std::vector<double>& fill,
                          const std::vector<uint8_t>& obstacle) = 0;
  virtual void step() = 0;  // collective
  virtual int64_t step_count() const = 0;

  virtual const SlabBlock& block() const = 0;  // this rank's slab
  // This rank's slab in the engine's state format (engine_state.h), a
  // lattice of the slab's width with its ghost columns.
  virtual std::string save_block_state() const = 0;

  // Collective: the liquid mass summed per rank, then over ranks in rank
  // order (the same bits on every rank; equal to the single-process sum
  // to round-off, not bit for bit).
  virtual double total_mass() const = 0;
  virtual double peak_speed() const = 0;     // collective: the largest over ranks
  virtual int64_t active_cells() const = 0;  // collective: summed over ranks
  virtual HaloTraffic traffic() const = 0;   // this rank's

  // Collective: the whole lattice's fields gathered on rank 0 from the
  // slabs, as LbmEngine's fill_field, type_field and macroscopic_fields give
  // them (x fastest); left empty on the other ranks.
  struct Fields {
    std::vector<double> fill;
    std::vector<CellType> types;
    std::vector<double> density, ux, uy;
  };
  virtual Fields gather_fields() const = 0;
};

// Collective over comm, whose size must be the plan's number of slabs; every
// rank passes the same whole-lattice config and plan.
std::unique_ptr<DecomposedLbm> make_decomposed_lbm(const LbmConfig& config,
                                                   StoragePrecision precision, const SlabPlan& plan,
                                                   MPI_Comm comm);

}  // namespace cosim::fluid::decomposition
