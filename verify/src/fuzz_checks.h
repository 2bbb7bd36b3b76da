// verify/src/fuzz_checks.h — the checks of the `nusselt-verify fuzz` campaign, run on any case
// (fuzz_case.h), generated or read from a reproducer file.
//
// Every check decides by itself whether it applies to a case (a case may lack what it needs: a
// face split by another's plane, two convex faces, a closed room) and counts its comparisons.
// A comparison is one of our answers against an independent reference or an invariant; a
// disagreement is a comparison that fails, or an exception where none is allowed. Checks:
//
//   predicates           Orient, PlaneSide, ImplicitSide, CompareAlongArc on inputs taken from the
//                        case (edges and vertices of its faces, x's horizon, the BSP's plane
//                        triples): robust/ against CGAL exact arithmetic (reference.h), all of
//                        them when a case has few, else a deterministic sample;
//   split                hemisphere::SplitByPlane of a face by another face's plane (what the 3D
//                        BSP does) against CGAL's exact kernel (fuzz_reference.h);
//   clip_nef             intersection, difference and union of two faces' projections, clipped to
//                        x's hemisphere, against Nef_polyhedron_S2 (nef_check.h): topology and
//                        area to 1e-12 sr. Slow (milliseconds); the campaign runs it on a sample;
//   visibility           hemisphere::Irradiance on the case and on a shuffled copy (faces in
//                        another order, every face's vertex list rotated): the same covered
//                        form factor and per-face form factors to 1e-12, the same H to 1e-12
//                        relative (plus 1e-12 times the largest radiosity); the invariants
//                        0 <= covered <= 1, covered = sum of the fragments; for closed cases
//                        |covered - 1| <= 1e-12. The order comparisons are skipped (and counted)
//                        where the BSP's rounded split points move geometry by more than 1e-12
//                        of x's distance from the split face (huge faces close to x), or where a
//                        vertex lies off another piece's plane by less than the rounding of
//                        coordinates (faces a few ulps apart): split points are constructions
//                        rounded once by design (polygon_bsp.h), and there the pieces as built
//                        differ from the faces by more than the tolerance;
//   lone_emitter         single faces as the only polygon of a scene: Irradiance's form factor,
//                        solid angle and H against Lambert's formula on the exactly
//                        horizon-clipped polygon in MPFR (fuzz_reference.h);
//   parallel_rectangles  for cases built so (FuzzCase::parallel_rectangles): the emitter's visible
//                        form factor against the exact rectangle decomposition.
//
// Tolerance of the measured quantities against the references (lone_emitter,
// parallel_rectangles): |ours - ref| <= 1e-12 |ref| + 64 eps P, eps = 2^-53, P the angular
// perimeter of the faces involved seen from x. The second term is the error model of
// form_factor.h for what the pipeline rounds: each direction v - x is rounded once (and each
// implicit vertex accurately rounded once), which moves the spherical polygon's boundary by
// about eps radians and changes its form factor by at most about eps times its perimeter; the
// documented absolute error of Lambert's sum (a few eps for large, edge-on and horizon-hugging
// polygons, where the relative bound does not hold) is of the same form. For a tiny polygon of
// angular size a at a generic (non-dyadic) position this allows a relative error of about
// 64 eps / a: the accuracy the rounded directions give (on dyadic positions the directions are
// exact and the relative error is a few eps).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <map>
#include <string>

#include "fuzz_case.h"

namespace nusselt::verify {

struct CheckResult {
  const char* name = "";
  bool applied = false;  // the case had what the check needs
  std::uint64_t comparisons = 0;
  std::vector<std::string> disagreements;  // at most a few, each self-contained (hex floats)
  std::uint64_t disagreement_count = 0;    // all of them
  // Cases where part of the check could not apply: visibility's order comparisons on cases
  // whose rounded 3D splits move geometry by more than 1e-12 of x's distance (fuzz_checks.cc,
  // SplitConditioning).
  std::uint64_t skipped = 0;
  // Named totals the campaign adds up per check and prints (bounds: "pairs", "eq8_exceeded",
  // "ratio_sum:<bound>"; the summary prints ratio sums as means over "pairs").
  std::map<std::string, double> sums;
};

struct CheckOptions {
  bool nef = true;  // run clip_nef (the campaign samples it; replay always runs it)
};

struct CheckSpec {
  const char* name;
  CheckResult (*run)(const FuzzCase& c, const CheckOptions& options);
};

// Every check, in the order above. A new layer adds its checks here (and lists them in its
// class, fuzz_campaign.h).
std::span<const CheckSpec> AllChecks();
const CheckSpec* FindCheck(std::string_view name);

// Angular perimeter of a polygon seen from x (radians; a measurement for tolerances).
double AngularPerimeter(const Vec3& x, std::span<const Vec3> polygon);

}  // namespace nusselt::verify
