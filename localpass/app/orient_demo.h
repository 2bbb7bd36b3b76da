// localpass/app/orient_demo.h — `nusselt demo`: naive double orientation against the exact one.
//
// The classic classroom experiment on robustness, in the 3D form nusselt uses: four points
// x, a, b, c that are nearly coplanar, with c moved over a grid of one-ulp steps. For each cell
// the demo evaluates Orient(x, a, b, c) = sign det(a - x, b - x, c - x) twice: with plain double
// arithmetic (internal::OrientNaive, what a program without robust predicates computes) and with
// nusselt::robust::Orient (exact), and counts the cells where the naive sign is wrong.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "nusselt/robust/predicates.h"
#include "nusselt/robust/stats.h"

namespace nusselt::app {

struct OrientDemoOptions {
  std::string out_dir = ".";  // folder for demo-orient.png; created when missing
  bool json = false;          // print one JSON object instead of the text report
};

// The grid: columns i = -32 .. 31 (left to right), rows j = 19 .. -20 (top to bottom).
inline constexpr int kDemoColumns = 64;
inline constexpr int kDemoRows = 40;

struct SignCounts {
  int positive = 0, negative = 0, zero = 0;
};

struct OrientDemoResult {
  robust::Vec3 x, a, b, c0;  // c of cell (i, j) is c0 + (i u, j u, 0)
  double step = 0;           // u, one ulp of c0's x and y coordinates
  // Signs per cell, [row][column], row 0 at the top (j = 19).
  std::array<std::array<robust::Sign, kDemoColumns>, kDemoRows> naive{}, exact{};
  SignCounts naive_counts, exact_counts;
  int naive_wrong = 0;                   // cells where the naive sign differs from the exact one
  int naive_opposite = 0;                //   of which naive has the opposite sign
  int naive_false_zero = 0;              //   naive says zero, exact does not
  int naive_missed_zero = 0;             //   exact says zero (c on the plane), naive does not
  int exact_closed_form_mismatches = 0;  // exact sign against the closed form sign(j - i)
  robust::PredicateStats stats;          // stage counters of the exact calls
  double seconds = 0;                    // time for both sign maps
};

// Evaluates both sign maps. Deterministic: the same result on every run and machine (the naive
// map depends only on IEEE double arithmetic with round-to-nearest and no contraction).
OrientDemoResult ComputeOrientDemo();

// Runs `nusselt demo`: checks (creates) out_dir, computes, writes <out_dir>/demo-orient.png
// (replacing an existing file of that name, files.h), prints the report or JSON.
// Returns the process exit status: 0, or 1 when the exact map disagrees with the closed form
// (which would be a bug in nusselt::robust). Throws nusselt::Error when the image cannot be
// written.
int RunOrientDemo(const OrientDemoOptions& options);

}  // namespace nusselt::app
