// localpass/src/render.cc — the frame pipeline (render.h).
#include "nusselt/localpass/render.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include <glm/geometric.hpp>

#include "nusselt/robust/error.h"

namespace nusselt::localpass {
namespace {

constexpr int kTile = 16;

std::string Reason(const Error& e) {
  const std::string what = e.what();
  const std::string prefix = std::string(ErrorCodeName(e.code())) + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

void Accumulate(GatherStats& a, const GatherStats& b) {
  a.patches_projected += b.patches_projected;
  a.voxels_projected += b.voxels_projected;
  a.voxels_covered += b.voxels_covered;
  a.covered += b.covered;
  a.bound_total += b.bound_total;
  a.bound_projected += b.bound_projected;
  a.contributed += b.contributed;
  a.bound_violations += b.bound_violations;
}

void Scale(GatherStats& a, double s) {
  a.patches_projected *= s;
  a.voxels_projected *= s;
  a.voxels_covered *= s;
  a.covered *= s;
  a.bound_total *= s;
  a.bound_projected *= s;
  a.contributed *= s;
  a.bound_violations *= s;
}

PixelResult RenderPixel(const scene::Scene& scene, const Raycaster& raycaster,
                        const PinholeCamera& camera, const Gather& gather, int spp, int col,
                        int row) {
  PixelResult out;
  bool all_covered = true;
  const auto offsets = camera.SampleOffsets(col, row, spp);
  for (const auto& [sx, sy] : offsets) {
    const Ray ray = camera.Generate(col, row, sx, sy);
    const std::optional<Hit> hit = raycaster.Intersect(ray.origin, ray.direction);
    if (!hit) continue;
    const scene::Face& face = scene.faces[static_cast<std::size_t>(hit->face)];
    // N towards the camera: the side x is seen from (render.h).
    const Vec3 n = hit->front ? hit->normal : -hit->normal;
    const Vec3 e = hit->front ? scene.Emission(face) : Vec3(0.0);
    const Vec3 rho = hit->front || scene.TwoSided(face) ? scene.Reflectance(face) : Vec3(0.0);
    GatherResult g;
    try {
      g = gather.Irradiance(hit->x, n, hit->face);
    } catch (const Error& err) {
      throw Error(err.code(), "pixel (" + std::to_string(col) + ", " + std::to_string(row) +
                                  "): " + Reason(err));
    }
    out.hit = true;
    out.B += e + rho * g.H;  // eq. 1
    out.H += g.H;
    Accumulate(out.stats, g.stats);
    all_covered = all_covered && g.stats.fully_covered;
    out.samples.push_back(PointSample{hit->x, n, g.H});
  }
  const double inv = 1.0 / static_cast<double>(offsets.size());
  out.B *= inv;
  out.H *= inv;
  if (!out.samples.empty()) Scale(out.stats, 1.0 / static_cast<double>(out.samples.size()));
  out.stats.fully_covered = out.hit && all_covered;
  return out;
}

}  // namespace

GatherResult BruteForceGather::Irradiance(const Vec3& x, const Vec3& n, int /*face*/) const {
  const scene::PointIrradiance r = scene::Irradiance(*exact_, x, n);
  GatherResult g;
  g.H = r.H;
  g.stats.patches_projected = static_cast<double>(r.patches_projected);
  g.stats.covered = r.covered;
  g.stats.fully_covered = r.fully_covered;
  return g;
}

Frame Render(const scene::Scene& scene, const Raycaster& raycaster, const PinholeCamera& camera,
             const Gather& gather, const RenderOptions& options) {
  if (options.spp < 1) throw Error(ErrorCode::kBadOption, "--spp must be at least 1");
  if (options.threads < 0) throw Error(ErrorCode::kBadOption, "--threads must be >= 0");
  Frame frame;
  frame.width = camera.width();
  frame.height = camera.height();
  frame.row_begin = options.row_begin;
  frame.row_end = options.row_end < 0 ? camera.height() : options.row_end;
  if (frame.row_begin < 0 || frame.row_begin > frame.row_end || frame.row_end > frame.height) {
    throw Error(ErrorCode::kBadOption, "rows [" + std::to_string(frame.row_begin) + ", " +
                                           std::to_string(frame.row_end) +
                                           ") are not inside the image");
  }
  const int rows = frame.row_end - frame.row_begin;
  frame.pixels.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(frame.width));
  const int tiles_x = (frame.width + kTile - 1) / kTile, tiles_y = (rows + kTile - 1) / kTile;
  const int tiles = tiles_x * tiles_y;
  int threads = options.threads == 0 ? static_cast<int>(std::thread::hardware_concurrency())
                                     : options.threads;
  threads = std::clamp(threads, 1, std::max(1, tiles));

  std::atomic<int> next_tile{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto start = std::chrono::steady_clock::now();
  const auto work = [&] {
    try {
      for (int t = next_tile++; t < tiles && !failed; t = next_tile++) {
        const int c0 = (t % tiles_x) * kTile, r0 = frame.row_begin + (t / tiles_x) * kTile;
        const int c1 = std::min(frame.width, c0 + kTile), r1 = std::min(frame.row_end, r0 + kTile);
        for (int row = r0; row < r1; ++row) {
          for (int col = c0; col < c1; ++col) {
            frame.pixels[static_cast<std::size_t>(row - frame.row_begin) * frame.width + col] =
                RenderPixel(scene, raycaster, camera, gather, options.spp, col, row);
          }
          done += static_cast<std::size_t>(c1 - c0);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  // With a progress callback every tile goes to a worker and the calling thread reports; else
  // the calling thread is one of the workers.
  const bool report = static_cast<bool>(options.progress);
  std::vector<std::thread> pool;
  for (int i = report ? 0 : 1; i < threads; ++i) pool.emplace_back(work);
  if (report) {
    const std::size_t total = frame.pixels.size();
    while (done < total && !failed) {
      options.progress(done, total);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  } else {
    work();
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  frame.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.progress) options.progress(frame.pixels.size(), frame.pixels.size());
  return frame;
}

}  // namespace nusselt::localpass
