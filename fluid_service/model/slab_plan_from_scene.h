// The decomposition of an LBM scene's lattice over MPI ranks, planned from
// its initial liquid (decomposition/slab_plan.h), for `cosim check
// --fluid-ranks N` and the decomposed service.
#pragma once

#include "decomposition/slab_plan.h"
#include "scene.pb.h"

namespace cosim::fluid {

// Slabs along x for `ranks` ranks, sized by the liquid and interface cells of
// the scene's initial fill (the water boxes, before grains are placed).
// bytes_per_cell: the storage per cell of the memory estimate. Throws
// std::invalid_argument for more ranks than lattice columns, or for a scene
// without an LBM fluid.
decomposition::SlabPlan slab_plan_from_scene(const scene::Scene& scene, int ranks,
                                             double bytes_per_cell);

}  // namespace cosim::fluid
