// hemisphere/src/irradiance.cc
#include "nusselt/hemisphere/irradiance.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "nusselt/hemisphere/coverage.h"
#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/hemisphere/projection.h"
#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

// The message of e without its leading code name ("bad-file: ").
std::string Reason(const Error& e) {
  const std::string what = e.what();
  const std::string prefix = std::string(ErrorCodeName(e.code())) + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

bool Finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Neumaier's compensated sum: the error does not grow with the number of fragments.
class CompensatedSum {
 public:
  void Add(double v) {
    const double t = sum_ + v;
    comp_ += std::fabs(sum_) >= std::fabs(v) ? (sum_ - t) + v : (v - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + comp_; }

 private:
  double sum_ = 0.0, comp_ = 0.0;
};

// The convex pieces of all faces, each with the face's index k as its id.
std::vector<ScenePolygon> Pieces(std::vector<SceneFace>& faces, std::vector<int>& ids,
                                 std::vector<Vec3>& radiosity) {
  std::vector<ScenePolygon> pieces;
  ids.reserve(faces.size());
  radiosity.reserve(faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    SceneFace& f = faces[k];
    if (!Finite(f.radiosity)) {
      throw Error(ErrorCode::kNonFiniteInput,
                  "face " + std::to_string(f.id) + ": non-finite radiosity");
    }
    std::vector<std::vector<Vec3>> convex;
    try {
      convex = ConvexPieces(f.vertices);
    } catch (const Error& e) {
      throw Error(e.code(), "face " + std::to_string(f.id) + ": " + Reason(e));
    }
    for (std::vector<Vec3>& c : convex) {
      pieces.push_back(ScenePolygon{std::move(c), static_cast<int>(k), f.id});
    }
    ids.push_back(f.id);
    radiosity.push_back(f.radiosity);
  }
  return pieces;
}

}  // namespace

ExactScene::ExactScene(std::vector<SceneFace> faces) : bsp_(Pieces(faces, ids_, radiosity_)) {}

PointIrradiance Irradiance(const ExactScene& scene, const Vec3& x, const Vec3& n,
                           const IrradianceOptions& options) {
  if (!Finite(x) || !Finite(n)) {
    throw Error(ErrorCode::kNonFiniteInput, "Irradiance: non-finite point or normal");
  }
  if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "Irradiance: the normal is zero");
  }
  PointIrradiance out;
  CoverageBsp cover(x, n);
  CompensatedSum covered, h[3];
  struct Acc {
    CompensatedSum solid_angle, form_factor;
  };
  // Key: (face index k, 0 for front / 1 for back).
  std::map<std::pair<std::size_t, int>, Acc> per_face;
  std::vector<VisibleFragment> visible;
  scene.bsp().FrontToBack(x, [&](const ScenePolygon& piece) {
    ++out.patches_projected;
    // Edge-on when x lies in the face's plane (exact input points), whether or not the piece's
    // rounded split vertices do. A piece whose own vertices put x on the other side of it (or in
    // its plane) while x is off the face's plane lies within rounding distance of x: it is
    // skipped (polygon_bsp.h: split pieces lie in their face's plane up to rounding only).
    const robust::Sign side = robust::Orient(piece.plane[0], piece.plane[1], piece.plane[2], x);
    if (side == robust::Sign::Zero) return true;
    // A piece with a vertex at x (a rounded split point can land there) lies, as a planar
    // polygon, in a plane through x: edge-on.
    if (std::find(piece.vertices.begin(), piece.vertices.end(), x) != piece.vertices.end()) {
      return true;
    }
    const Projection pr = ProjectConvex(x, piece.vertices);
    if (pr.polygon.empty() || pr.front_facing != (side == robust::Sign::Positive)) return true;
    if (!pr.front_facing && options.cull_backfaces) return true;
    const ConvexPolygon above = ClipToHemisphere(x, n, pr.polygon);
    if (above.empty()) return true;
    visible.clear();
    cover.Insert(above, piece.id, &visible);
    const std::size_t k = static_cast<std::size_t>(piece.id);
    const Vec3& b = scene.radiosity(k);
    for (const VisibleFragment& f : visible) {
      const std::vector<Vec3> d = MeasureDirections(x, f.polygon.vertices, f.polygon.edges);
      const PolygonMeasure m = Measure(d, n);
      covered.Add(m.form_factor);
      if (pr.front_facing) {
        for (int c = 0; c < 3; ++c) h[c].Add(b[c] * m.form_factor);  // eq. 4
      }
      if (options.want_fragments) {
        Acc& acc = per_face[{k, pr.front_facing ? 0 : 1}];
        acc.solid_angle.Add(m.solid_angle);
        acc.form_factor.Add(m.form_factor);
      }
    }
    return !cover.FullyCovered();
  });
  out.covered = covered.value();
  out.H = Vec3(h[0].value(), h[1].value(), h[2].value());
  out.fully_covered = cover.FullyCovered();
  if (options.want_fragments) {
    std::multimap<std::pair<int, int>, FaceFragment> sorted;
    for (const auto& [key, acc] : per_face) {
      const FaceFragment f{scene.id(key.first), key.second == 0, acc.solid_angle.value(),
                           acc.form_factor.value()};
      sorted.emplace(std::make_pair(f.face, key.second), f);
    }
    for (const auto& [key, f] : sorted) out.fragments.push_back(f);
  }
  return out;
}

}  // namespace nusselt::hemisphere
