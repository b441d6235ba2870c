// From a scene to a ready grain engine, and what a run writes about grains.
//
// The run loop calls, in this order:
//   GrainSetup setup = build_grain_setup(scene, scene_dir);   // engine + walls + grains
//   each coupling step of length dt:
//     engine.set_external_loads(...)                         // hydrodynamic loads (wet scenes)
//     engine.advance(dt, setup.substeps_for(dt));
//     if (setup.gate_wall >= 0 && t >= setup.gate_release_time) release_gate(setup);
//   on output: write_grain_vtp(...), and for the front history front_position(...)
//   at the end: analyse_deposit(...), write_deposit_profile_csv(...),
//               write_final_state_csv(...), front_settling_time(...).
//
// Geometry: the floor is y = 0, the left wall x = 0, the right wall
// x = domain.length, the top wall y = domain.height; the gate, if
// grains.gate_x is set, is a vertical segment x = gate_x over the domain
// height, removed by release_gate().
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "grain_engine.h"
#include "io/vtk.h"
#include "sample_generation.h"
#include "scene.pb.h"

namespace cosim::grain {

struct GrainSetup {
  std::unique_ptr<GrainEngine> engine;
  std::string engine_name;  // "dem" or "box2d"
  GrainEngineConfig config;

  int floor_wall = -1, left_wall = -1, right_wall = -1, top_wall = -1;
  int gate_wall = -1;            // -1: no gate (or released)
  double gate_x = 0;             // m
  double gate_release_time = 0;  // s (grains.gate_release_T * reference time)

  // The engine sub-step, s: dem::run_step (just under max_dt_fraction of the
  // critical step) or box2d::run_step (a tenth of the mean radius at the
  // free-fall speed of the column, sqrt(2 g H)).
  double step = 0;
  double critical_time_step = 0;  // s (DEM; 0 for Box2D)
  // coupling.substeps if set (> 0), else enough sub-steps of at most `step`.
  int fixed_substeps = 0;
  int substeps_for(double coupling_dt) const;

  std::vector<SampleGrain> initial_grains;  // as placed, m
  double column_width = 0;                  // m, initial extent of the grains in x (from x = 0)
  double column_height = 0;                 // m, top of the highest grain
  // Of the column: the generator's for a generated sample, measured on the
  // grains (measure_sample) for a grain file; 0 when the column is too low
  // for the measuring band (a grain or two).
  double packing_fraction = 0;
  double mean_radius = 0;  // m

  // grains.rough_bed: the fixed grains of the bed (x, y = r, r; ids are the
  // engine's fixed-disc indices), and the height of its highest top, by which
  // the column was lifted. column_height stays the column's own height.
  std::vector<SampleGrain> rough_bed;
  double bed_height = 0;  // m
};

// Throws BadInput (common/bad_input.h) for a grain file that cannot be read,
// std::invalid_argument for a scene without grains.
GrainSetup build_grain_setup(const scene::Scene& scene, const std::string& scene_dir);

// Removes the gate (no-op when there is none or it is already gone).
void release_gate(GrainSetup& setup);

// Number of grains a sample column of this size holds at the packing fraction
// the compaction reaches (0.825, see docs/grains.md), for SampleGeneration
// with count = 0.
int derived_grain_count(const BetaDiameterDistribution& distribution, double width, double height);

// ------------------------------------------------------------ deposit analysis

struct DepositAnalysis {
  std::vector<char> in_pile;  // per body: 1 if in the pile connected to the left wall
  int pile_count = 0;
  int outside_count = 0;    // grains not connected to the pile
  double front = 0;         // m, right-most extent x + r of the pile
  double runout = 0;        // m, front - initial column width
  double final_height = 0;  // m, highest point y + r of the pile
};

// The pile is the set of grains connected to the left wall (x = 0) through
// contacts, where two discs touch if their gap is below `tolerance` (m) and a
// disc touches the wall if x - r < tolerance. O(N log N).
DepositAnalysis analyse_deposit(const BodyStates& states, double initial_width, double tolerance);

// Front of the pile connected to the left wall (a DepositAnalysis' front).
double front_position(const BodyStates& states, double tolerance);

// The earliest time after which the front stays within 1 % of the run-out of
// its final value: min t_k with |front_j - front_last| < 0.01*runout for all
// j >= k. times and fronts are the history, in order.
double front_settling_time(const std::vector<double>& times, const std::vector<double>& fronts,
                           double runout);

// Deposit surface: the height of the pile's top, y + sqrt(r^2 - (x - x_i)^2)
// maximised over its grains, at bin centres of width `bin` from x = 0 to the
// front. Columns x,height in m.
bool write_deposit_profile_csv(const std::string& path, const BodyStates& states,
                               const DepositAnalysis& deposit, double bin,
                               std::string* error = nullptr);

// ------------------------------------------------------------ writers

// ParaView PolyData: one point per grain with radius, velocity (vector),
// angular_velocity, angle, contact_force (sum of contact-force magnitudes, N/m)
// and id; FieldData: the frame stamp and the units.
bool write_grain_vtp(const std::string& path, const BodyStates& states,
                     const std::vector<double>& contact_force, const io::VtkFrameStamp& stamp,
                     std::string* error = nullptr);

// grains.csv, long form: appends one row per grain (step,t,T,id,x,y,angle,vx,
// vy,omega,radius; SI) for the frame, with the units line and header first
// when the file is new or empty. One write per frame, flushed.
bool append_grain_frame_csv(const std::string& path, const BodyStates& states,
                            const io::VtkFrameStamp& stamp, std::string* error = nullptr);
// Keeps the header and the rows of steps <= last_step (a restored run
// continues from there); a missing file stays missing.
bool cut_grain_frames_csv(const std::string& path, int64_t last_step, std::string* error = nullptr);

// CSV id,x,y,r,vx,vy,omega (SI).
bool write_final_state_csv(const std::string& path, const BodyStates& states,
                           std::string* error = nullptr);

}  // namespace cosim::grain
