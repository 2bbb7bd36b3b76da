// python/src/scene.cc — nusselt.Scene: scene::LoadScene, the exact brute-force irradiance of
// scene::ExactScene (exact_scene.h) over arrays of points and normals, the global pass
// (octree/radiosity.h), the local passes over an octree (localpass/bounded_gather.h: the exact
// pass OctreeGather, the error-bounded BoundedGather) and the frame (localpass/render.h).
//
// A Scene holds the scene::Scene read by LoadScene (every format LoadScene knows: OBJ/MTL today,
// Mitsuba XML and builtin:NAME as their readers land) and, built on first use and kept, the
// ExactScene of its direct lighting (DirectRadiosity: each face sends its emission from its
// front). irradiance() with explicit radiosities builds a fresh ExactScene for that call.
// Global illumination: solve() runs the coarse global pass (Octree::Build on the emission,
// SolveRadiosity, Rebuilt on the solution) and returns a GlobalSolution holding the lit octree;
// irradiance(direct=False) gathers over it exactly (octree::Gather, eq. 4 with the solved
// radiosities), with the solution given or, without one, the default one (solved once, kept).
//
// Which pass a query runs (ChoosePass): method "brute_force" (ExactScene over the faces, the
// radiosity= faces, or the lit octree's patches; the reference) or "octree" (the local pass over
// the octree of the emission, direct lighting, or of the solution: exact with tolerance 0,
// localpass::OctreeGather; error-bounded with tolerance > 0, localpass::BoundedGather with the
// bound and stop rule named). Without a method: "octree" when a tolerance is given or the
// lighting is global, else "brute_force". render() runs localpass::Render with the same gather
// irradiance() would use, so a pixel's H is irradiance() at its sample's point and normal.
// Queries run with the GIL released, on `threads` threads (ExactScene, Octree and the gathers
// are immutable and thread-safe).
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "bind.h"
#include "nusselt/localpass/bounded_gather.h"
#include "nusselt/localpass/camera.h"
#include "nusselt/localpass/raycast.h"
#include "nusselt/localpass/render.h"
#include "nusselt/octree/bounds.h"
#include "nusselt/octree/gather.h"
#include "nusselt/octree/octree.h"
#include "nusselt/octree/radiosity.h"
#include "nusselt/octree/solution.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/load.h"

namespace nusselt::python {
namespace {

using namespace nb::literals;
namespace sc = nusselt::scene;
namespace oc = nusselt::octree;
namespace lp = nusselt::localpass;

using F64 = nb::ndarray<nb::numpy, double>;
using I64 = nb::ndarray<nb::numpy, std::int64_t>;
using Bools = nb::ndarray<nb::numpy, bool>;
using F32 = nb::ndarray<nb::numpy, float>;
// Radiosity per face: (F, 3) front only, or (F, 2, 3) front and back.
using RadiosityArray = nb::ndarray<const double, nb::device::cpu>;

// The global pass on a scene: the octree rebuilt on the solved radiosities, and the solve's
// figures.
struct PySolution {
  std::shared_ptr<const oc::Octree> lit;
  oc::OctreeParams params;
  std::size_t patches_built = 0;  // patches of the octree built on emission (the unknowns' owners)
  int iterations = 0;
  double residual = 0.0;
  bool converged = false;
  double max_row_sum_error = 0.0;
  std::size_t form_factor_entries = 0;
  double seconds_form_factors = 0.0, seconds_solve = 0.0;
  // What save() writes (octree/solution.h): the radiosities of the octree built on emission.
  std::shared_ptr<const oc::Solution> file;
};

PySolution Solve(const sc::Scene& scene, const oc::OctreeParams& params,
                 const oc::RadiosityOptions& options) {
  const oc::Octree built = oc::Octree::Build(scene, params);
  const oc::RadiositySolution s = oc::SolveRadiosity(built, options);
  PySolution out;
  out.lit = std::make_shared<const oc::Octree>(built.Rebuilt(s.radiosity));
  out.params = params;
  out.patches_built = built.patches().size();
  out.iterations = s.iterations;
  out.residual = s.residual;
  out.converged = s.converged;
  out.max_row_sum_error = s.max_row_sum_error;
  out.form_factor_entries = s.form_factor_entries;
  out.seconds_form_factors = s.seconds_form_factors;
  out.seconds_solve = s.seconds_solve;
  out.file = std::make_shared<const oc::Solution>(oc::MakeSolution(scene, built, s));
  return out;
}

// A solution read back from SOLUTION.json (octree/solution.h: Build on its parameters,
// CheckSolution against this scene, Rebuilt on its radiosities). The file holds no solve
// figures beyond iterations, residual and max_row_sum_error; converged is read as false.
PySolution LoadSolution(const sc::Scene& scene, const std::string& path) {
  const oc::Solution s = oc::ReadSolution(path);
  const oc::Octree built = oc::Octree::Build(scene, s.params);
  oc::CheckSolution(s, scene, built, path);
  PySolution out;
  out.lit = std::make_shared<const oc::Octree>(built.Rebuilt(s.radiosity));
  out.params = s.params;
  out.patches_built = built.patches().size();
  out.iterations = s.iterations;
  out.residual = s.residual;
  out.max_row_sum_error = s.max_row_sum_error;
  out.file = std::make_shared<const oc::Solution>(s);
  return out;
}

struct PyScene {
  sc::Scene scene;
  std::once_flag direct_once;
  std::shared_ptr<const sc::ExactScene> direct;
  std::once_flag direct_octree_once;
  std::shared_ptr<const oc::Octree> direct_octree;  // Octree::Build on the emission, defaults
  std::once_flag global_once;
  std::unique_ptr<PySolution> global;  // the default solution (solve() with its defaults)

  const PySolution& DefaultSolution(int threads) {
    std::call_once(global_once, [&] {
      oc::RadiosityOptions options;
      options.threads = threads;
      global = std::make_unique<PySolution>(Solve(scene, oc::OctreeParams{}, options));
    });
    return *global;
  }

  const std::shared_ptr<const sc::ExactScene>& Direct() {
    // call_once: one build even when two threads ask (the GIL is released while building).
    std::call_once(direct_once, [this] {
      const std::vector<sc::SideRadiosity> b = sc::DirectRadiosity(scene);
      direct = std::make_shared<const sc::ExactScene>(scene, b);
    });
    return direct;
  }

  // The octree of direct lighting: built on the emission (every patch sends its face's E from
  // the front), OctreeParams' defaults.
  const std::shared_ptr<const oc::Octree>& DirectOctree() {
    std::call_once(direct_octree_once, [this] {
      direct_octree = std::make_shared<const oc::Octree>(oc::Octree::Build(scene, {}));
    });
    return direct_octree;
  }
};

// What a query gathers: brute force over an ExactScene, or an octree pass (exact when
// tolerance == 0, error-bounded otherwise). Chosen from the arguments before any work, so a bad
// option costs nothing.
struct PassChoice {
  bool brute_force = false;
  lp::BoundedOptions bounded;  // tolerance 0: the exact pass
};

PassChoice ChoosePass(const std::string& function, const std::string& method,
                      std::optional<double> tolerance, const std::string& bound,
                      const std::string& stop, bool lighting_from_faces) {
  PassChoice c;
  const std::optional<oc::BoundKind> kind = oc::ParseBoundKind(bound);
  if (!kind) {
    throw Error(ErrorCode::kBadOption,
                function + ": bound '" + bound + "' is not eq7, eq8 or conservative");
  }
  const std::optional<lp::StopRule> rule = lp::ParseStopRule(stop);
  if (!rule) {
    throw Error(ErrorCode::kBadOption,
                function + ": stop '" + stop + "' is not paper or guaranteed");
  }
  c.bounded.bound = *kind;
  c.bounded.stop = *rule;
  c.bounded.tolerance = tolerance.value_or(0.0);
  // The library's own check and message (BoundedGather's constructor validates the options and
  // only stores the octree, which is not needed for that).
  if (tolerance) lp::BoundedGather(nullptr, c.bounded);
  if (method.empty()) {
    c.brute_force = !tolerance && lighting_from_faces;
  } else if (method == "brute_force") {
    c.brute_force = true;
  } else if (method == "octree") {
    c.brute_force = false;
  } else {
    throw Error(ErrorCode::kBadOption,
                function + ": method '" + method + "' is not brute_force or octree");
  }
  if (c.brute_force && c.bounded.tolerance != 0.0) {
    throw Error(ErrorCode::kBadOption, function +
                                           ": a tolerance > 0 needs method='octree' (the brute "
                                           "force is exact)");
  }
  return c;
}

// The ExactScene of the lit octree's patches, each sending its solved radiosity, coplanar
// patches ranked by their face (the reference the CLI's `render --brute-force` uses too).
std::shared_ptr<const sc::ExactScene> PatchScene(const oc::Octree& lit) {
  std::vector<sc::Face> faces;
  std::vector<sc::SideRadiosity> b;
  std::vector<int> rank;
  for (const oc::Patch& p : lit.patches()) {
    faces.push_back(sc::Face{p.vertices, -1, {}});
    b.push_back(p.radiosity);
    rank.push_back(p.face);
  }
  return std::make_shared<const sc::ExactScene>(faces, b, rank);
}

// The gather of an octree pass.
std::unique_ptr<lp::Gather> OctreePass(std::shared_ptr<const oc::Octree> octree,
                                       const PassChoice& c) {
  if (c.bounded.tolerance == 0.0) return std::make_unique<lp::OctreeGather>(std::move(octree));
  return std::make_unique<lp::BoundedGather>(std::move(octree), c.bounded);
}

std::vector<sc::SideRadiosity> ReadRadiosity(const RadiosityArray& r, std::size_t faces) {
  const bool front_only = r.ndim() == 2 && r.shape(1) == 3;
  const bool both = r.ndim() == 3 && r.shape(1) == 2 && r.shape(2) == 3;
  if (!front_only && !both) {
    throw Error(ErrorCode::kPrecondition,
                "irradiance: radiosity must have shape (F, 3) or (F, 2, 3)");
  }
  if (r.shape(0) != faces) {
    throw Error(ErrorCode::kPrecondition, "irradiance: radiosity has " +
                                              std::to_string(r.shape(0)) + " rows, the scene " +
                                              std::to_string(faces) + " faces");
  }
  std::vector<sc::SideRadiosity> out(faces);
  const double* p = r.data();
  for (std::size_t k = 0; k < faces; ++k) {
    for (std::size_t side = 0; side < (both ? 2u : 1u); ++side) {
      Vec3 v;
      for (std::size_t c = 0; c < 3; ++c) {
        const std::int64_t off = static_cast<std::int64_t>(k) * r.stride(0) +
                                 (both ? static_cast<std::int64_t>(side) * r.stride(1) +
                                             static_cast<std::int64_t>(c) * r.stride(2)
                                       : static_cast<std::int64_t>(c) * r.stride(1));
        v[static_cast<int>(c)] = p[off];
      }
      if (!robust::IsFinite(v)) {
        throw Error(ErrorCode::kNonFiniteInput, "irradiance: argument radiosity, row " +
                                                    std::to_string(k) + ": non-finite value " +
                                                    FormatVec(v));
      }
      (side == 0 ? out[k].front : out[k].back) = v;
    }
  }
  return out;
}

// Checks what every query needs of its lighting arguments: solution= only for the global pass,
// threads >= 1. Returns whether the lighting is global (direct=False without radiosity=).
bool CheckLighting(const std::string& function, bool direct, bool has_radiosity,
                   const PySolution* solution, int threads) {
  if (solution != nullptr && (direct || has_radiosity)) {
    throw Error(ErrorCode::kBadOption, function +
                                           ": solution= is the global pass: it needs "
                                           "direct=False and no radiosity=");
  }
  if (threads < 1) {
    throw Error(ErrorCode::kBadOption,
                function + ": threads must be at least 1 (got " + std::to_string(threads) + ")");
  }
  return !direct && !has_radiosity;
}

// What a query gathers over, built with the GIL released (the default solution and the direct
// octree are built on first use and kept): exactly one of `exact` (brute force) and `gather`
// (an octree pass) is set.
struct Prepared {
  std::shared_ptr<const sc::ExactScene> exact;
  std::unique_ptr<lp::Gather> gather;
};

Prepared Prepare(PyScene& self, const PassChoice& c, bool global,
                 const std::vector<sc::SideRadiosity>* radiosity, const PySolution* solution,
                 int threads) {
  Prepared p;
  std::shared_ptr<const oc::Octree> octree;
  if (global) {
    octree = (solution != nullptr ? *solution : self.DefaultSolution(threads)).lit;
  } else if (radiosity != nullptr) {
    p.exact = std::make_shared<const sc::ExactScene>(self.scene, *radiosity);
    return p;
  } else if (c.brute_force) {
    p.exact = self.Direct();
    return p;
  } else {
    octree = self.DirectOctree();
  }
  if (c.brute_force) {
    p.exact = PatchScene(*octree);
  } else {
    p.gather = OctreePass(std::move(octree), c);
  }
  return p;
}

// The irradiance at every row: (H (N, 3), covered (N,), patches_projected (N,), fully_covered
// (N,)).
std::tuple<F64, F64, I64, Bools> Irradiance(PyScene& self, const Rows& points, const Rows& normals,
                                            bool direct, std::optional<RadiosityArray> radiosity,
                                            const PySolution* solution, bool cull_backfaces,
                                            int threads, const std::string& method,
                                            std::optional<double> tolerance,
                                            const std::string& bound, const std::string& stop) {
  const bool global = CheckLighting("irradiance", direct, radiosity.has_value(), solution, threads);
  const PassChoice choice = ChoosePass("irradiance", method, tolerance, bound, stop, !global);
  if (radiosity && !choice.brute_force) {
    throw Error(ErrorCode::kBadOption,
                "irradiance: radiosity= needs method='brute_force' (the octree passes gather the "
                "emission or a solution)");
  }
  if (cull_backfaces && (global || !choice.brute_force)) {
    throw Error(ErrorCode::kBadOption,
                "irradiance: cull_backfaces applies to the brute force with direct lighting or "
                "radiosity= only (the passes over an octree see both sides)");
  }
  const RowView vp(points, "points"), vn(normals, "normals");
  const std::size_t n = BroadcastRows("irradiance", {&vp, &vn});
  std::vector<sc::SideRadiosity> b;
  if (radiosity) b = ReadRadiosity(*radiosity, self.scene.faces.size());

  F64 h = NewArray<double>(n, 3);
  F64 covered = NewArray<double>(n);
  I64 projected = NewArray<std::int64_t>(n);
  Bools full = NewArray<bool>(n);
  double* ph = h.data();
  double* pc = covered.data();
  std::int64_t* pp = projected.data();
  bool* pf = full.data();
  {
    nb::gil_scoped_release release;
    vp.CheckFinite("irradiance");
    vn.CheckFinite("irradiance");
    for (std::size_t i = 0; i < vn.rows(); ++i) {
      if (vn[i] == Vec3(0.0)) {
        throw Error(ErrorCode::kDegenerateInput,
                    "irradiance: argument normals, row " + std::to_string(i) + ": zero normal");
      }
    }
    const Prepared pass =
        Prepare(self, choice, global, radiosity ? &b : nullptr, solution, threads);
    sc::IrradianceOptions options;
    options.cull_backfaces = cull_backfaces;

    // Rows [begin, end) on one thread; the first error of any thread is rethrown.
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto work = [&](std::size_t begin, std::size_t end) {
      try {
        for (std::size_t i = begin; i < end; ++i) {
          Vec3 hi;
          if (pass.gather) {
            const lp::GatherResult r = pass.gather->Irradiance(vp[i], vn[i], -1);
            hi = r.H;
            pc[i] = r.stats.covered;
            pp[i] = static_cast<std::int64_t>(r.stats.patches_projected);
            pf[i] = r.stats.fully_covered;
          } else {
            const sc::PointIrradiance r = sc::Irradiance(*pass.exact, vp[i], vn[i], options);
            hi = r.H;
            pc[i] = r.covered;
            pp[i] = static_cast<std::int64_t>(r.patches_projected);
            pf[i] = r.fully_covered;
          }
          ph[3 * i] = hi.x;
          ph[3 * i + 1] = hi.y;
          ph[3 * i + 2] = hi.z;
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    };
    const std::size_t t =
        std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(n, 1));
    if (t <= 1) {
      work(0, n);
    } else {
      std::vector<std::thread> pool;
      for (std::size_t k = 0; k < t; ++k) pool.emplace_back(work, n * k / t, n * (k + 1) / t);
      for (std::thread& th : pool) th.join();
    }
    if (failure) std::rethrow_exception(failure);
  }
  return {h, covered, projected, full};
}

// A new numpy array of the given shape, zero-initialised.
template <class T>
nb::ndarray<nb::numpy, T> NewShaped(std::initializer_list<std::size_t> shape) {
  std::size_t count = 1;
  for (std::size_t d : shape) count *= d;
  T* data = new T[count == 0 ? 1 : count]();
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<T*>(p); });
  return nb::ndarray<nb::numpy, T>(data, shape.size(), shape.begin(), owner);
}

// The frame: (image B (h, w, 3) float32, H (h, w, 3) float64, hit (h, w), patches_projected
// (h, w) float64 (means over the pixel's samples that hit), and the samples that hit, in pixel
// order then sample order: pixel (S, 2) as (col, row), p (S, 3), n (S, 3), H (S, 3)).
using RenderArrays = std::tuple<F32, F64, Bools, F64, I64, F64, F64, F64>;

RenderArrays RenderFrame(PyScene& self, int width, int height,
                         std::optional<std::vector<double>> camera, int spp, bool direct,
                         const PySolution* solution, int threads, const std::string& method,
                         std::optional<double> tolerance, const std::string& bound,
                         const std::string& stop) {
  if (threads < 0) {
    throw Error(ErrorCode::kBadOption, "render: threads must be >= 0 (0: every core; got " +
                                           std::to_string(threads) + ")");
  }
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool global = CheckLighting("render", direct, false, solution, threads);
  const PassChoice choice = ChoosePass("render", method, tolerance, bound, stop, !global);
  sc::Camera cam;
  if (camera) {
    if (camera->size() != 10) {
      throw Error(ErrorCode::kBadOption,
                  "render: camera must be (eye, look_at, up, vertical_fov_degrees), 10 numbers");
    }
    const std::vector<double>& c = *camera;
    cam.eye = Vec3(c[0], c[1], c[2]);
    cam.look_at = Vec3(c[3], c[4], c[5]);
    cam.up = Vec3(c[6], c[7], c[8]);
    cam.vertical_fov_degrees = c[9];
  } else if (self.scene.camera) {
    cam = *self.scene.camera;
  } else {
    throw Error(ErrorCode::kBadOption,
                "render: " + self.scene.source +
                    " has no camera: give camera=(eye, look_at, up, vertical_fov_degrees)");
  }
  if (spp < 1) throw Error(ErrorCode::kBadOption, "render: spp must be at least 1");
  // PinholeCamera checks the view and the size (kBadOption naming what is wrong).
  const lp::PinholeCamera pinhole(cam, width, height);
  lp::Frame frame;
  {
    nb::gil_scoped_release release;
    sc::RequireFaces(self.scene, "render");
    const lp::Raycaster raycaster(self.scene.faces);
    Prepared pass = Prepare(self, choice, global, nullptr, solution, threads);
    if (!pass.gather) pass.gather = std::make_unique<lp::BruteForceGather>(pass.exact);
    lp::RenderOptions options;
    options.spp = spp;
    options.threads = threads;
    frame = lp::Render(self.scene, raycaster, pinhole, *pass.gather, options);
  }
  const std::size_t w = static_cast<std::size_t>(width), hgt = static_cast<std::size_t>(height);
  F32 image = NewShaped<float>({hgt, w, 3});
  F64 irr = NewShaped<double>({hgt, w, 3});
  Bools hit = NewShaped<bool>({hgt, w});
  F64 patches = NewShaped<double>({hgt, w});
  std::size_t samples = 0;
  for (const lp::PixelResult& p : frame.pixels) samples += p.samples.size();
  I64 pixel = NewArray<std::int64_t>(samples, 2);
  F64 sp = NewArray<double>(samples, 3), sn = NewArray<double>(samples, 3),
      sh = NewArray<double>(samples, 3);
  std::size_t s = 0;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const lp::PixelResult& p = frame.at(col, row);
      const std::size_t k = static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col);
      for (int c = 0; c < 3; ++c) {
        image.data()[3 * k + static_cast<std::size_t>(c)] = static_cast<float>(p.B[c]);
        irr.data()[3 * k + static_cast<std::size_t>(c)] = p.H[c];
      }
      hit.data()[k] = p.hit;
      patches.data()[k] = p.stats.patches_projected;
      for (const lp::PointSample& q : p.samples) {
        pixel.data()[2 * s] = col;
        pixel.data()[2 * s + 1] = row;
        for (int c = 0; c < 3; ++c) {
          sp.data()[3 * s + static_cast<std::size_t>(c)] = q.p[c];
          sn.data()[3 * s + static_cast<std::size_t>(c)] = q.n[c];
          sh.data()[3 * s + static_cast<std::size_t>(c)] = q.H[c];
        }
        ++s;
      }
    }
  }
  return {image, irr, hit, patches, pixel, sp, sn, sh};
}

std::unique_ptr<PyScene> Load(
    const std::string& source, double planarity_tolerance, bool allow_non_planar,
    bool allow_missing_materials, bool two_sided,
    const std::vector<std::pair<std::string, std::vector<double>>>& emitters) {
  sc::LoadOptions options;
  options.planarity_tolerance = planarity_tolerance;
  options.allow_non_planar = allow_non_planar;
  options.allow_missing_materials = allow_missing_materials;
  options.two_sided = two_sided;
  for (const auto& [name, rgb] : emitters) {
    if (rgb.size() != 3) {
      throw Error(ErrorCode::kBadOption, "load: emitter '" + name + "' needs 3 values (RGB), got " +
                                             std::to_string(rgb.size()));
    }
    options.emitters.push_back({name, Vec3(rgb[0], rgb[1], rgb[2])});
  }
  auto out = std::make_unique<PyScene>();
  {
    nb::gil_scoped_release release;
    out->scene = sc::LoadScene(source, options);
  }
  return out;
}

}  // namespace

void RegisterScene(nb::module_& m) {
  nb::class_<PySolution>(m, "GlobalSolution",
                         "The coarse global pass of a scene (octree/radiosity.h): patches and "
                         "the energy octree (eq. 5, 6), the radiosity B_i = E_i + rho_i sum_j "
                         "F_ij B_j solved by Gauss-Seidel, and the octree rebuilt on it. Pass it "
                         "to Scene.irradiance(direct=False, solution=...).")
      .def_prop_ro(
          "patches", [](const PySolution& s) { return s.lit->patches().size(); },
          "Patches of the lit octree (rebuilt on the solution).")
      .def_prop_ro(
          "patches_solved", [](const PySolution& s) { return s.patches_built; },
          "Patches the radiosity was solved on (the octree built on emission).")
      .def_prop_ro(
          "leaves", [](const PySolution& s) { return s.lit->leaf_count(); },
          "Leaf voxels of the lit octree.")
      .def_prop_ro(
          "depth", [](const PySolution& s) { return s.lit->depth(); },
          "Deepest voxel level of the lit octree (root 0).")
      .def_prop_ro(
          "iterations", [](const PySolution& s) { return s.iterations; },
          "Gauss-Seidel sweeps done.")
      .def_prop_ro(
          "residual", [](const PySolution& s) { return s.residual; },
          "Relative residual after the last sweep.")
      .def_prop_ro(
          "converged", [](const PySolution& s) { return s.converged; },
          "The residual reached the tolerance within max_iterations.")
      .def_prop_ro(
          "max_row_sum_error", [](const PySolution& s) { return s.max_row_sum_error; },
          "max_i |sum_j F_ij - 1| (meaningful in closed scenes only).")
      .def_prop_ro(
          "form_factor_entries", [](const PySolution& s) { return s.form_factor_entries; },
          "Non-zero form factors F_ij.")
      .def_prop_ro(
          "seconds",
          [](const PySolution& s) {
            return std::make_pair(s.seconds_form_factors, s.seconds_solve);
          },
          "(form factors, solve) wall times in seconds.")
      .def(
          "patch_radiosity",
          [](const PySolution& s) {
            const auto& p = s.lit->patches();
            nb::ndarray<nb::numpy, double> out = NewArray<double>(p.size(), 6);
            for (std::size_t i = 0; i < p.size(); ++i) {
              const Vec3 f = p[i].radiosity.front, b = p[i].radiosity.back;
              double* r = out.data() + 6 * i;
              for (int c = 0; c < 3; ++c) {
                r[c] = f[c];
                r[3 + c] = b[c];
              }
            }
            return out;
          },
          "(P, 6): front RGB and back RGB radiosity of every patch of the lit octree.")
      .def(
          "save",
          [](const PySolution& s, const std::string& path) {
            nb::gil_scoped_release release;
            oc::WriteSolution(path, *s.file);
          },
          "path"_a,
          "Writes the solution as SOLUTION.json (octree/solution.h: the scene's fingerprint, the "
          "octree parameters, every patch's radiosity with 17 significant digits, so that it "
          "reads back bit for bit), the file `nusselt render --solution` reads. Raises "
          "FileError (\"bad-file: PATH: cannot write\") when it cannot write.");
  nb::class_<PyScene>(m, "Scene",
                      "A scene read by nusselt.load (scene/scene.h): planar faces, "
                      "counter-clockwise seen from the front, with materials (diffuse "
                      "reflectance, emission from the front side, sidedness).")
      .def_prop_ro(
          "source", [](const PyScene& s) { return s.scene.source; },
          "The source as given to load (a path or builtin:NAME).")
      .def_prop_ro(
          "face_count", [](const PyScene& s) { return s.scene.faces.size(); },
          "The number of faces.")
      .def_prop_ro(
          "emitter_count", [](const PyScene& s) { return s.scene.EmitterCount(); },
          "The number of faces with a non-zero emission in some channel.")
      .def_prop_ro(
          "material_names",
          [](const PyScene& s) {
            std::vector<std::string> out;
            for (const sc::Material& mat : s.scene.materials) out.push_back(mat.name);
            return out;
          },
          "The materials' names, in the scene's order.")
      .def_prop_ro(
          "warnings", [](const PyScene& s) { return s.scene.warnings; },
          "The readers' warnings (\"FILE:LINE: ...\"); they never change the geometry.")
      .def(
          "face",
          [](const PyScene& s, std::size_t k) {
            if (k >= s.scene.faces.size()) {
              throw Error(ErrorCode::kPrecondition,
                          "face: index " + std::to_string(k) + " out of range (" +
                              std::to_string(s.scene.faces.size()) + " faces)");
            }
            const sc::Face& f = s.scene.faces[k];
            F64 out = NewArray<double>(f.vertices.size(), 3);
            for (std::size_t i = 0; i < f.vertices.size(); ++i) {
              for (int c = 0; c < 3; ++c)
                out.data()[3 * i + static_cast<std::size_t>(c)] = f.vertices[i][c];
            }
            return out;
          },
          "k"_a, "The vertices of face k as a (m, 3) array, counter-clockwise seen from its front.")
      .def(
          "face_emission",
          [](const PyScene& s) {
            F64 out = NewArray<double>(s.scene.faces.size(), 3);
            for (std::size_t k = 0; k < s.scene.faces.size(); ++k) {
              const Vec3 e = s.scene.Emission(s.scene.faces[k]);
              for (int c = 0; c < 3; ++c) out.data()[3 * k + static_cast<std::size_t>(c)] = e[c];
            }
            return out;
          },
          "The emission E of every face's front side, (F, 3) (W m^-2; 0 without a material).")
      .def(
          "_solve",
          [](PyScene& self, double max_patch_size, double energy_threshold, int max_level,
             int threads, double tolerance, int max_iterations) {
            oc::OctreeParams params;
            params.max_patch_size = max_patch_size;
            params.energy_threshold = energy_threshold;
            params.max_level = max_level;
            oc::RadiosityOptions options;
            options.threads = threads;
            options.tolerance = tolerance;
            options.max_iterations = max_iterations;
            nb::gil_scoped_release release;
            return Solve(self.scene, params, options);
          },
          "max_patch_size"_a, "energy_threshold"_a, "max_level"_a, "threads"_a, "tolerance"_a,
          "max_iterations"_a, "The global pass; see nusselt.Scene.solve.")
      .def("_irradiance", &Irradiance, "points"_a, "normals"_a, "direct"_a, "radiosity"_a.none(),
           "solution"_a.none(), "cull_backfaces"_a, "threads"_a, "method"_a, "tolerance"_a.none(),
           "bound"_a, "stop"_a,
           "Irradiance rows (H, covered, patches_projected, fully_covered); see "
           "nusselt.Scene.irradiance.")
      .def(
          "load_solution",
          [](PyScene& self, const std::string& path) {
            nb::gil_scoped_release release;
            return LoadSolution(self.scene, path);
          },
          "path"_a,
          "A GlobalSolution read from a SOLUTION.json (GlobalSolution.save, `nusselt "
          "radiosity`): the octree built on its parameters and rebuilt on its radiosities. "
          "Raises FileError (\"bad-file: PATH: reason\") for a missing or malformed file and "
          "for a solution made for another scene (fingerprint, face or patch count). Its "
          "converged is False (the file does not say).")
      .def("_render", &RenderFrame, "width"_a, "height"_a, "camera"_a.none(), "spp"_a, "direct"_a,
           "solution"_a.none(), "threads"_a, "method"_a, "tolerance"_a.none(), "bound"_a, "stop"_a,
           "localpass::Render: (image, H, hit, patches_projected, sample pixel, p, n, H); see "
           "nusselt.Scene.render.");
  m.def("_load", &Load, "source"_a, "planarity_tolerance"_a, "allow_non_planar"_a,
        "allow_missing_materials"_a, "two_sided"_a, "emitters"_a,
        "scene::LoadScene with its options; see nusselt.load.");
}

}  // namespace nusselt::python
