// scene/src/exact_scene.cc — ExactScene and the brute-force Irradiance (exact_scene.h).
#include "nusselt/scene/exact_scene.h"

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

namespace nusselt::scene {
namespace {

using hemisphere::ScenePolygon;

// The message of e without its leading code name ("bad-file: ").
std::string Reason(const Error& e) {
  const std::string what = e.what();
  const std::string prefix = std::string(ErrorCodeName(e.code())) + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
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

// "face K" and, when the face says where it was read from, " (FILE:LINE)".
std::string FaceName(const Face& f, std::size_t k) {
  std::string name = "face " + std::to_string(k);
  if (!f.where.file.empty()) name += " (" + f.where.ToString() + ")";
  return name;
}

// The convex pieces of all faces, each with the face's index k as its id and rank[k] (or k) as
// its rank.
std::vector<ScenePolygon> Pieces(std::span<const Face> faces,
                                 std::span<const SideRadiosity> radiosity,
                                 std::span<const int> rank) {
  if (radiosity.size() != faces.size() || (!rank.empty() && rank.size() != faces.size())) {
    throw Error(ErrorCode::kPrecondition, "ExactScene: " + std::to_string(faces.size()) +
                                              " faces but " + std::to_string(radiosity.size()) +
                                              " radiosities and " + std::to_string(rank.size()) +
                                              " ranks (one per face, or no ranks)");
  }
  std::vector<ScenePolygon> pieces;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    if (!robust::IsFinite(radiosity[k].front) || !robust::IsFinite(radiosity[k].back)) {
      throw Error(ErrorCode::kNonFiniteInput, FaceName(faces[k], k) + ": non-finite radiosity");
    }
    std::vector<std::vector<Vec3>> convex;
    try {
      convex = hemisphere::ConvexPieces(faces[k].vertices);
    } catch (const Error& e) {
      throw Error(e.code(), FaceName(faces[k], k) + ": " + Reason(e));
    }
    const int id = static_cast<int>(k);
    for (std::vector<Vec3>& c : convex) {
      pieces.push_back(ScenePolygon{std::move(c), id, rank.empty() ? id : rank[k]});
    }
  }
  return pieces;
}

}  // namespace

std::vector<SideRadiosity> DirectRadiosity(const Scene& scene) {
  std::vector<SideRadiosity> b;
  b.reserve(scene.faces.size());
  for (const Face& f : scene.faces) b.push_back(SideRadiosity{scene.Emission(f), Vec3(0.0)});
  return b;
}

ExactScene::ExactScene(std::span<const Face> faces, std::span<const SideRadiosity> radiosity,
                       std::span<const int> rank)
    : bsp_(Pieces(faces, radiosity, rank)) {
  radiosity_.assign(radiosity.begin(), radiosity.end());
}

PointIrradiance Irradiance(const ExactScene& scene, const Vec3& x, const Vec3& n,
                           const IrradianceOptions& options) {
  if (!robust::IsFinite(x) || !robust::IsFinite(n)) {
    throw Error(ErrorCode::kNonFiniteInput, "Irradiance: non-finite point or normal");
  }
  if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "Irradiance: the normal is zero");
  }
  PointIrradiance out;
  hemisphere::CoverageBsp cover(x, n);
  CompensatedSum covered, h[3];
  struct Acc {
    CompensatedSum solid_angle, form_factor;
  };
  // Key: (face index k, 0 for front / 1 for back).
  std::map<std::pair<std::size_t, int>, Acc> per_face;
  std::vector<hemisphere::VisibleFragment> visible;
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
    const hemisphere::Projection pr = hemisphere::ProjectConvex(x, piece.vertices);
    if (pr.polygon.empty() || pr.front_facing != (side == robust::Sign::Positive)) return true;
    if (!pr.front_facing && options.cull_backfaces) return true;
    const hemisphere::ConvexPolygon above = hemisphere::ClipToHemisphere(x, n, pr.polygon);
    if (above.empty()) return true;
    visible.clear();
    cover.Insert(above, piece.id, &visible);
    const std::size_t k = static_cast<std::size_t>(piece.id);
    const Vec3& b = pr.front_facing ? scene.radiosity(k).front : scene.radiosity(k).back;
    for (const hemisphere::VisibleFragment& f : visible) {
      const std::vector<Vec3> d =
          hemisphere::MeasureDirections(x, f.polygon.vertices, f.polygon.edges);
      const hemisphere::PolygonMeasure m = hemisphere::Measure(d, n);
      covered.Add(m.form_factor);
      for (int c = 0; c < 3; ++c) h[c].Add(b[c] * m.form_factor);  // eq. 4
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
    // per_face is ordered by (face, side): the order the header promises.
    for (const auto& [key, acc] : per_face) {
      out.fragments.push_back(FaceFragment{static_cast<int>(key.first), key.second == 0,
                                           acc.solid_angle.value(), acc.form_factor.value()});
    }
  }
  return out;
}

}  // namespace nusselt::scene
