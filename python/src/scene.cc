// python/src/scene.cc — nusselt.Scene: scene::LoadScene and the exact brute-force irradiance of
// scene::ExactScene (exact_scene.h) over arrays of points and normals.
//
// A Scene holds the scene::Scene read by LoadScene (every format LoadScene knows: OBJ/MTL today,
// Mitsuba XML and builtin:NAME as their readers land) and, built on first use and kept, the
// ExactScene of its direct lighting (DirectRadiosity: each face sends its emission from its
// front). irradiance() with explicit radiosities builds a fresh ExactScene for that call.
// Queries run with the GIL released, on `threads` threads (ExactScene is immutable and
// Irradiance thread-safe).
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
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/load.h"

namespace nusselt::python {
namespace {

using namespace nb::literals;
namespace sc = nusselt::scene;

using F64 = nb::ndarray<nb::numpy, double>;
using I64 = nb::ndarray<nb::numpy, std::int64_t>;
using Bools = nb::ndarray<nb::numpy, bool>;
// Radiosity per face: (F, 3) front only, or (F, 2, 3) front and back.
using RadiosityArray = nb::ndarray<const double, nb::device::cpu>;

struct PyScene {
  sc::Scene scene;
  std::once_flag direct_once;
  std::unique_ptr<sc::ExactScene> direct;

  const sc::ExactScene& Direct() {
    // call_once: one build even when two threads ask (the GIL is released while building).
    std::call_once(direct_once, [this] {
      const std::vector<sc::SideRadiosity> b = sc::DirectRadiosity(scene);
      direct = std::make_unique<sc::ExactScene>(scene, b);
    });
    return *direct;
  }
};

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

// The irradiance at every row: (H (N, 3), covered (N,), patches_projected (N,), fully_covered
// (N,)).
std::tuple<F64, F64, I64, Bools> Irradiance(PyScene& self, const Rows& points, const Rows& normals,
                                            bool direct, std::optional<RadiosityArray> radiosity,
                                            bool cull_backfaces, int threads) {
  if (!direct && !radiosity) {
    throw Error(ErrorCode::kBadOption,
                "irradiance: direct=False needs the global pass (radiosities of every face), "
                "which nusselt does not have yet; pass the radiosities as radiosity=");
  }
  if (threads < 1) {
    throw Error(ErrorCode::kBadOption,
                "irradiance: threads must be at least 1 (got " + std::to_string(threads) + ")");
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
    std::unique_ptr<sc::ExactScene> own;
    if (radiosity) own = std::make_unique<sc::ExactScene>(self.scene, b);
    const sc::ExactScene& es = own ? *own : self.Direct();
    sc::IrradianceOptions options;
    options.cull_backfaces = cull_backfaces;

    // Rows [begin, end) on one thread; the first error of any thread is rethrown.
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto work = [&](std::size_t begin, std::size_t end) {
      try {
        for (std::size_t i = begin; i < end; ++i) {
          const sc::PointIrradiance r = sc::Irradiance(es, vp[i], vn[i], options);
          ph[3 * i] = r.H.x;
          ph[3 * i + 1] = r.H.y;
          ph[3 * i + 2] = r.H.z;
          pc[i] = r.covered;
          pp[i] = static_cast<std::int64_t>(r.patches_projected);
          pf[i] = r.fully_covered;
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
      .def("_irradiance", &Irradiance, "points"_a, "normals"_a, "direct"_a = true,
           "radiosity"_a = nb::none(), "cull_backfaces"_a = false, "threads"_a = 1,
           "Exact irradiance rows (H, covered, patches_projected, fully_covered); see "
           "nusselt.Scene.irradiance.");
  m.def("_load", &Load, "source"_a, "planarity_tolerance"_a, "allow_non_planar"_a,
        "allow_missing_materials"_a, "two_sided"_a, "emitters"_a,
        "scene::LoadScene with its options; see nusselt.load.");
}

}  // namespace nusselt::python
