// bench/src/curves/error_stats.cc — error statistics and the tables (error_stats.h).
#include "error_stats.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "nusselt/robust/error.h"

namespace nusselt::bench {

const char* const kCurveColumns =
    "bound,stop,tolerance,patches_projected_mean,patches_projected_fraction,voxels_projected_mean,"
    "max_rel_error,mean_rel_error,p99_rel_error,seconds,bound_tightness";
const char* const kTimeColumns =
    "method,parameter,seconds,max_rel_error,mean_rel_error,p99_rel_error";

double RelativeError(const Vec3& a, const Vec3& e) {
  double worst = -1.0;
  for (int c = 0; c < 3; ++c) {
    if (e[c] > 0.0) worst = std::max(worst, std::abs(a[c] - e[c]) / e[c]);
  }
  return worst;
}

std::vector<double> RelativeErrorMap(const std::vector<Vec3>& a, const std::vector<Vec3>& exact) {
  if (a.size() != exact.size()) {
    throw Error(ErrorCode::kPrecondition, "RelativeErrorMap: images of " +
                                              std::to_string(a.size()) + " and " +
                                              std::to_string(exact.size()) + " pixels");
  }
  std::vector<double> map(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) map[i] = RelativeError(a[i], exact[i]);
  return map;
}

ErrorStats Summarise(const std::vector<double>& map) {
  std::vector<double> e;
  e.reserve(map.size());
  for (double v : map) {
    if (v >= 0.0) e.push_back(v);
  }
  ErrorStats s;
  s.pixels = e.size();
  if (e.empty()) return s;
  std::sort(e.begin(), e.end());
  double sum = 0.0;
  for (double v : e) sum += v;
  s.max = e.back();
  s.mean = sum / static_cast<double>(e.size());
  // Nearest rank: the smallest value with at least 99 % of the errors at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(e.size())));
  s.p99 = e[std::max<std::size_t>(rank, 1) - 1];
  return s;
}

std::string Num(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

std::string CurvesCsv(const std::vector<CurveRow>& rows) {
  std::string s = std::string(kCurveColumns) + "\n";
  for (const CurveRow& r : rows) {
    s += r.bound + "," + r.stop + "," + Num(r.tolerance) + "," + Num(r.patches_projected_mean) +
         "," + Num(r.patches_projected_fraction) + "," + Num(r.voxels_projected_mean) + "," +
         Num(r.max_rel_error) + "," + Num(r.mean_rel_error) + "," + Num(r.p99_rel_error) + "," +
         Num(r.seconds) + "," + Num(r.bound_tightness) + "\n";
  }
  return s;
}

std::string TimesCsv(const std::vector<TimeRow>& rows) {
  std::string s = std::string(kTimeColumns) + "\n";
  for (const TimeRow& r : rows) {
    s += r.method + "," + Num(r.parameter) + "," + Num(r.seconds) + "," + Num(r.max_rel_error) +
         "," + Num(r.mean_rel_error) + "," + Num(r.p99_rel_error) + "\n";
  }
  return s;
}

std::string CurvesJson(const std::vector<CurveRow>& rows) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const CurveRow& r : rows) {
    j.push_back({{"bound", r.bound},
                 {"stop", r.stop},
                 {"tolerance", r.tolerance},
                 {"patches_projected_mean", r.patches_projected_mean},
                 {"patches_projected_fraction", r.patches_projected_fraction},
                 {"voxels_projected_mean", r.voxels_projected_mean},
                 {"max_rel_error", r.max_rel_error},
                 {"mean_rel_error", r.mean_rel_error},
                 {"p99_rel_error", r.p99_rel_error},
                 {"seconds", r.seconds},
                 {"bound_tightness", r.bound_tightness}});
  }
  return j.dump(2) + "\n";
}

}  // namespace nusselt::bench
