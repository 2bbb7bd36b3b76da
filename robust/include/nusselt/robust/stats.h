// nusselt/robust/stats.h — how many calls each predicate stage resolved.
//
// Counters are per thread (no atomics, no locks on the hot path). A report that runs work on
// several threads reads ThreadPredicateStats() on each worker at the end and adds the results
// with operator+=. Counting is always on; its cost is one increment per call.
#pragma once

#include <cstdint>

namespace nusselt::robust {

// Calls resolved by each stage of one predicate (see predicates.h for the stages).
struct StageCounts {
  std::uint64_t triage = 0;     // double evaluation with error bound was certain
  std::uint64_t shortcut = 0;   // combinatorial exact zero or decided by exact signs of sub-terms
  std::uint64_t refine = 0;     // double-word evaluation with error bound was certain
  std::uint64_t expansion = 0;  // exact floating-point expansion arithmetic
  std::uint64_t gmp = 0;        // GMP integers (inputs outside the expansion-safe range)

  std::uint64_t total() const { return triage + shortcut + refine + expansion + gmp; }
  StageCounts& operator+=(const StageCounts& o) {
    triage += o.triage;
    shortcut += o.shortcut;
    refine += o.refine;
    expansion += o.expansion;
    gmp += o.gmp;
    return *this;
  }
};

// One StageCounts per public predicate; each call that returns increments exactly one counter
// (calls that throw are not counted). CircleSide counts under Orient or PlaneSide;
// CompareAlongArc counts the stage that decided its degree-6 part under its own entry (its
// side evaluations are not counted again), and so does ImplicitSide for its internal signs.
struct PredicateStats {
  StageCounts orient;
  StageCounts plane_side;
  StageCounts implicit_side;
  StageCounts compare_along_arc;

  PredicateStats& operator+=(const PredicateStats& o) {
    orient += o.orient;
    plane_side += o.plane_side;
    implicit_side += o.implicit_side;
    compare_along_arc += o.compare_along_arc;
    return *this;
  }
};

// Counters of the calling thread since it started or since its last ResetThreadPredicateStats().
PredicateStats ThreadPredicateStats();
void ResetThreadPredicateStats();

}  // namespace nusselt::robust
