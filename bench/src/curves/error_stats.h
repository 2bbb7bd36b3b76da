// bench/src/curves/error_stats.h — how far an image is from the exact one, and the tables of
// `nusselt-bench curves` (curves_command.h) as CSV and JSON.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "nusselt/robust/predicates.h"

namespace nusselt::bench {

using robust::Vec3;

// The relative error of pixel value a against the exact value e: the largest over the channels c
// with e_c > 0 of |a_c - e_c| / e_c; negative (no error defined) when no channel of e is > 0 (a
// miss or a black pixel: nothing to be relative to).
double RelativeError(const Vec3& a, const Vec3& e);

struct ErrorStats {
  std::size_t pixels = 0;  // pixels with an error defined (some exact channel > 0)
  double max = 0.0, mean = 0.0;
  double p99 = 0.0;  // nearest-rank 99th percentile: the ceil(0.99 n)-th smallest error
};

// Per-pixel relative errors of image a against exact (same size, else kPrecondition); entries
// without an error defined are -1 in the returned map.
std::vector<double> RelativeErrorMap(const std::vector<Vec3>& a, const std::vector<Vec3>& exact);
// Statistics of the entries >= 0 of a map (all zero when there is none).
ErrorStats Summarise(const std::vector<double>& map);

// One row of curves.csv (the columns, in order).
struct CurveRow {
  std::string bound, stop;
  double tolerance = 0.0;
  double patches_projected_mean = 0.0;      // over pixels that hit a surface
  double patches_projected_fraction = 0.0;  // the mean over the octree's patch count
  double voxels_projected_mean = 0.0;
  double max_rel_error = 0.0, mean_rel_error = 0.0, p99_rel_error = 0.0;
  double seconds = 0.0;          // wall time of the frame's pixels
  double bound_tightness = 0.0;  // sum of contributed / sum of the projected leaves' bounds
};
extern const char* const kCurveColumns;  // the CSV header line (no newline)

// One row of error_vs_time.csv: a Monte Carlo run (method "monte-carlo", parameter = rays per
// point) or an error-bounded one (method "BOUND:STOP", parameter = tolerance).
struct TimeRow {
  std::string method;
  double parameter = 0.0;
  double seconds = 0.0;
  double max_rel_error = 0.0, mean_rel_error = 0.0, p99_rel_error = 0.0;
};
extern const char* const kTimeColumns;

// CSV text: header line then one line per row, numbers in shortest round-trip form.
std::string CurvesCsv(const std::vector<CurveRow>& rows);
std::string TimesCsv(const std::vector<TimeRow>& rows);
// JSON text: an array of objects keyed by the column names.
std::string CurvesJson(const std::vector<CurveRow>& rows);

// Shortest decimal that reads back as v (std::to_chars); "nan"/"inf" never occur in our rows.
std::string Num(double v);

}  // namespace nusselt::bench
