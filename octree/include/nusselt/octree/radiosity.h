// nusselt/octree/radiosity.h — the coarse global pass: RGB radiosity per patch,
//
//   B_i = E_i + rho_i * sum_j F_ij B_j        (paper eq. 1 summed over patches, per channel),
//
// over the octree's patches (both sides of two-sided patches are unknowns of their own).
//
// Form factors. F_ij is the form factor from patch i's centre (Patch::centre, with the normal of
// the side solved for) to the part of side s of patch j visible from there: one exact gather
// (gather.h) per patch side, occlusion included, with the patch's own face excluded (a planar face
// does not see itself). F is a point-to-area approximation of the patch-to-patch factor (the
// paper's coarse solution); rows sum to the covered fraction of the centre's hemisphere, 1 in a
// closed scene: max_row_sum_error = max_i |sum_j F_ij - 1| measures that (meaningful only in
// closed scenes).
//
// Solution. Gauss–Seidel sweeps over the unknowns in patch order, until the relative residual
//   r = max_i max_channel |E_i + rho_i (F B)_i - B_i| / max_i max_channel B_i
// is <= options.tolerance (checked after each sweep, on the updated B) or max_iterations sweeps
// are done (then converged = false). It converges for rho < 1 and row sums <= 1 (a contraction in
// the max norm, factor max rho * max row sum).
//
// Threads: the gathers (the cost) run on `threads` std::threads over the patch sides; the result
// does not depend on the thread count (each row is computed by one thread, in patch order).
//
// After solving, the caller rebuilds the octree on the solution: octree.Rebuilt(solution.radiosity)
// (octree.h says why the rebuild keeps the radiosity function).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "nusselt/octree/octree.h"

namespace nusselt::octree {

struct RadiosityOptions {
  int threads = 1;            // >= 1 (0: std::thread::hardware_concurrency())
  double tolerance = 1e-9;    // relative residual to stop at, > 0
  int max_iterations = 1000;  // Gauss–Seidel sweeps, >= 1
  // Called from the calling thread with (rows done, rows in all) while form factors are
  // computed, then (sweep, max_iterations) while solving. May be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct RadiositySolution {
  std::vector<SideRadiosity> radiosity;  // per patch of the octree solved on
  int iterations = 0;
  double residual = 0.0;  // the relative residual above, after the last sweep
  bool converged = false;
  double max_row_sum_error = 0.0;
  std::size_t form_factor_entries = 0;  // non-zero F_ij
  double seconds_form_factors = 0.0, seconds_solve = 0.0;
};

// Solves on the octree's patches. Throws kPrecondition when the scene has no emitter ("no
// emitter: every patch has E = 0, the radiosity is 0"), kBadOption for bad options.
RadiositySolution SolveRadiosity(const Octree& octree, const RadiosityOptions& options = {});

}  // namespace nusselt::octree
