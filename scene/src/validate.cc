// scene/src/validate.cc — the face rules every reader applies (validate.h).
#include "nusselt/scene/validate.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/robust/error.h"

namespace nusselt::scene {
namespace {

// The message of e without its leading code name ("degenerate-input: ").
std::string Reason(const Error& e) {
  const std::string what = e.what();
  const std::string prefix = std::string(ErrorCodeName(e.code())) + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

// Three significant digits, for messages.
std::string Num(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

}  // namespace

Planarity MeasurePlanarity(std::span<const Vec3> v) {
  Planarity p;
  if (v.empty()) return p;
  Vec3 c(0.0);
  for (const Vec3& q : v) c += q;
  c /= static_cast<double>(v.size());
  Vec3 n(0.0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec3 a = v[i] - c, b = v[(i + 1) % v.size()] - c;
    n += Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
  }
  const double nl = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec3 d = v[i] - c;
    const double di = nl > 0.0 ? std::fabs(n.x * d.x + n.y * d.y + n.z * d.z) / nl : 0.0;
    if (di > p.deviation) {
      p.deviation = di;
      p.worst = i;
    }
    for (std::size_t j = i + 1; j < v.size(); ++j) {
      const Vec3 e = v[j] - v[i];
      p.diameter = std::max(p.diameter, std::sqrt(e.x * e.x + e.y * e.y + e.z * e.z));
    }
  }
  return p;
}

void ValidateFace(const Face& face, std::size_t index, const LoadOptions& options,
                  std::vector<std::string>& warnings) {
  const std::vector<Vec3>& v = face.vertices;
  const std::string where = face.where.ToString() + ": face " + std::to_string(index) + ": ";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i].x) || !std::isfinite(v[i].y) || !std::isfinite(v[i].z)) {
      throw Error(ErrorCode::kBadFile,
                  where + "vertex " + std::to_string(i + 1) + " is not finite (NaN or infinite)");
    }
  }
  std::set<std::tuple<double, double, double>> distinct;
  for (const Vec3& p : v) distinct.emplace(p.x, p.y, p.z);
  if (distinct.size() < 3) {
    throw Error(ErrorCode::kBadFile, where + "fewer than 3 distinct vertices");
  }
  if (distinct.size() != v.size()) {
    // A polygon that visits a point twice (f 1 2 3 2, or a repeated corner) is not simple.
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (std::size_t j = i + 1; j < v.size(); ++j) {
        if (v[i] == v[j]) {
          throw Error(ErrorCode::kBadFile, where + "not a simple polygon: its vertices " +
                                               std::to_string(i + 1) + " and " +
                                               std::to_string(j + 1) + " are the same point");
        }
      }
    }
  }
  const hemisphere::FaceShape shape = hemisphere::AnalyzeFace(v);
  if (shape.degenerate) {
    throw Error(ErrorCode::kBadFile, where + "zero area (all vertices are collinear)");
  }
  if (!shape.planar) {
    const Planarity p = MeasurePlanarity(v);
    if (p.deviation > options.planarity_tolerance * p.diameter) {
      const std::string msg = where + "not planar: vertex " + std::to_string(p.worst) + " is " +
                              Num(p.deviation) + " from the face's plane, " + Num(p.relative()) +
                              " of its diameter " + Num(p.diameter) + " (tolerance " +
                              Num(options.planarity_tolerance) + ")";
      if (!options.allow_non_planar) throw Error(ErrorCode::kBadFile, msg);
      warnings.push_back(msg + "; split into triangles");
    }
  }
  try {
    (void)hemisphere::ConvexPieces(v);
  } catch (const Error& e) {
    throw Error(ErrorCode::kBadFile, where + Reason(e));
  }
}

}  // namespace nusselt::scene
