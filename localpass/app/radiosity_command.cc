// localpass/app/radiosity_command.cc — `nusselt radiosity` (info_command.h).
#include "radiosity_command.h"

#include <filesystem>

#include "files.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "nusselt/octree/radiosity.h"
#include "nusselt/octree/solution.h"
#include "nusselt/robust/error.h"
#include "png_image.h"
#include "scene_args.h"

namespace nusselt::app {
namespace {

using robust::Vec3;

// A flat-shaded picture of the patches' front or back B: one ray per pixel against every patch's
// fan triangles (Moller-Trumbore, nearest hit). A preview, not the renderer.
void WritePreview(const scene::Scene& s, const octree::Octree& lit, const std::string& path) {
  scene::Camera cam;
  if (s.camera) {
    cam = *s.camera;
  } else {
    const octree::Voxel& root = lit.voxels()[0];
    Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const octree::Patch& p : lit.patches()) {
      for (const Vec3& v : p.vertices) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
      }
    }
    (void)root;
    cam.eye = lo + (hi - lo) * Vec3(0.9, 0.7, 0.9);
    cam.look_at = lo + (hi - lo) * Vec3(0.2, 0.3, 0.1);
    cam.up = Vec3(0, 1, 0);
    cam.vertical_fov_degrees = 60;
  }
  int w = cam.width > 0 ? cam.width : 320, h = cam.height > 0 ? cam.height : 240;
  while (w > 400) {
    w /= 2;
    h = std::max(1, h / 2);
  }
  const Vec3 f = glm::normalize(cam.look_at - cam.eye);
  const Vec3 r = glm::normalize(glm::cross(f, cam.up));
  const Vec3 u = glm::cross(r, f);
  const double t = std::tan(cam.vertical_fov_degrees * M_PI / 360.0);
  struct Tri {
    Vec3 a, e1, e2;
    int patch;
  };
  std::vector<Tri> tris;
  for (std::size_t i = 0; i < lit.patches().size(); ++i) {
    const auto& v = lit.patches()[i].vertices;
    for (std::size_t k = 1; k + 1 < v.size(); ++k) {
      tris.push_back(Tri{v[0], v[k] - v[0], v[k + 1] - v[0], static_cast<int>(i)});
    }
  }
  std::vector<Vec3> px(static_cast<std::size_t>(w) * h, Vec3(0.0));
  std::vector<double> lum;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double sx = (2 * (x + 0.5) / w - 1) * t * w / h, sy = (1 - 2 * (y + 0.5) / h) * t;
      const Vec3 d = glm::normalize(f + sx * r + sy * u);
      double best = std::numeric_limits<double>::infinity();
      Vec3 c(0.0);
      for (const Tri& tr : tris) {
        const Vec3 p = glm::cross(d, tr.e2);
        const double det = glm::dot(tr.e1, p);
        if (std::fabs(det) < 1e-300) continue;
        const Vec3 s0 = cam.eye - tr.a;
        const double uu = glm::dot(s0, p) / det;
        if (uu < 0 || uu > 1) continue;
        const Vec3 q = glm::cross(s0, tr.e1);
        const double vv = glm::dot(d, q) / det;
        if (vv < 0 || uu + vv > 1) continue;
        const double dist = glm::dot(tr.e2, q) / det;
        if (dist > 1e-9 && dist < best) {
          best = dist;
          const octree::Patch& pa = lit.patches()[static_cast<std::size_t>(tr.patch)];
          c = glm::dot(d, pa.normal) < 0 ? pa.radiosity.front : pa.radiosity.back;
        }
      }
      px[static_cast<std::size_t>(y) * w + x] = c;
      lum.push_back(octree::MaxChannel(c));
    }
  }
  std::sort(lum.begin(), lum.end());
  const double scale = std::max(lum[lum.size() * 99 / 100], 1e-300);
  RgbImage img(w, h, Rgb8{});
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Vec3 c = px[static_cast<std::size_t>(y) * w + x] / scale;
      auto q = [](double v) {
        return static_cast<std::uint8_t>(
            std::lround(255 * std::pow(std::clamp(v, 0.0, 1.0), 1 / 2.2)));
      };
      img.Set(x, y, Rgb8{q(c.x), q(c.y), q(c.z)});
    }
  }
  WritePng(img, path);
}

}  // namespace

int RunRadiosity(const RadiosityCommandOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // Outputs are checked before the work (files.h): their folders are created, and a folder or
  // device already at an output's name is an error.
  for (const std::string& out : {options.out, options.preview}) {
    if (out.empty()) continue;
    CheckOutputDir(std::filesystem::path(out).parent_path().string());
    CheckOutputFile(out);
  }
  const scene::Scene s = LoadSceneArgs(options.scene);
  scene::RequireFaces(s, "nusselt radiosity");
  const octree::Octree built = octree::Octree::Build(s, options.scene.params);
  octree::RadiosityOptions ro;
  ro.threads = options.threads;
  ro.tolerance = options.tolerance;
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto start = std::chrono::steady_clock::now();
  if (tty) {
    ro.progress = [&, phase = 0, last = std::size_t{0}](std::size_t done, std::size_t all) mutable {
      if (done < last) phase = 1;  // the solve restarts the count
      last = done;
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = done > 0 && phase == 0
                             ? el * static_cast<double>(all - done) / static_cast<double>(done)
                             : 0;
      std::fprintf(stderr, "\r%s %zu/%zu  %.0f s, eta %.0f s   ",
                   phase == 0 ? "form factors" : "sweep", done, all, el, eta);
      if (phase == 0 && done == all) std::fprintf(stderr, "\n");
    };
  }
  const octree::RadiositySolution sol = octree::SolveRadiosity(built, ro);
  if (tty) std::fprintf(stderr, "\n");
  const octree::Solution saved = octree::MakeSolution(s, built, sol);
  octree::WriteSolution(options.out, saved);
  const octree::Octree lit = built.Rebuilt(sol.radiosity);
  if (!options.preview.empty()) WritePreview(s, lit, options.preview);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json j = {{"scene", s.source},
                            {"polygons", s.faces.size()},
                            {"patches", built.patches().size()},
                            {"voxels", built.voxels().size()},
                            {"patches_rebuilt", lit.patches().size()},
                            {"voxels_rebuilt", lit.voxels().size()},
                            {"iterations", sol.iterations},
                            {"residual", sol.residual},
                            {"converged", sol.converged},
                            {"max_row_sum_error", sol.max_row_sum_error},
                            {"form_factor_entries", sol.form_factor_entries},
                            {"threads", options.threads},
                            {"seconds_form_factors", sol.seconds_form_factors},
                            {"seconds_solve", sol.seconds_solve},
                            {"seconds", seconds},
                            {"out", options.out}};
  std::printf("%s\n", j.dump().c_str());
  return sol.converged ? 0 : 1;
}

}  // namespace nusselt::app
