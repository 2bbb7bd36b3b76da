// octree/src/radiosity.cc — form factors by exact gathers and Gauss–Seidel (radiosity.h).
#include "nusselt/octree/radiosity.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "nusselt/octree/gather.h"
#include "nusselt/robust/error.h"

namespace nusselt::octree {
namespace {

// One unknown: side `front` of patch `patch`; its row of F.
struct Row {
  int patch;
  bool front;
  std::vector<std::pair<int, double>> f;  // (unknown index, F_ij)
  double sum = 0.0;                       // covered fraction of the hemisphere
};

}  // namespace

RadiositySolution SolveRadiosity(const Octree& octree, const RadiosityOptions& options) {
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance)) {
    throw Error(ErrorCode::kBadOption, "radiosity tolerance must be positive and finite");
  }
  if (options.max_iterations < 1) {
    throw Error(ErrorCode::kBadOption, "radiosity max_iterations must be >= 1");
  }
  if (options.threads < 0) throw Error(ErrorCode::kBadOption, "threads must be >= 0");
  const std::vector<Patch>& patches = octree.patches();
  bool emits = false;
  for (const Patch& p : patches) emits |= MaxChannel(p.emission) > 0;
  if (!emits) {
    throw Error(ErrorCode::kPrecondition,
                "no emitter: every patch has emission 0, so the radiosity is 0 everywhere (give "
                "a material Ke, or --emitter MATERIAL=R,G,B)");
  }
  // Unknowns: the front of every patch, the back of two-sided ones.
  std::vector<Row> rows;
  std::vector<int> index_front(patches.size(), -1), index_back(patches.size(), -1);
  for (std::size_t i = 0; i < patches.size(); ++i) {
    index_front[i] = static_cast<int>(rows.size());
    rows.push_back(Row{static_cast<int>(i), true, {}, 0.0});
    if (patches[i].two_sided) {
      index_back[i] = static_cast<int>(rows.size());
      rows.push_back(Row{static_cast<int>(i), false, {}, 0.0});
    }
  }
  // Form factors: one exact gather per unknown, rows shared out by an atomic counter.
  const auto t0 = std::chrono::steady_clock::now();
  int threads = options.threads == 0 ? static_cast<int>(std::thread::hardware_concurrency())
                                     : options.threads;
  threads = std::max(1, threads);
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  auto work = [&]() {
    try {
      while (!failed) {
        const std::size_t r = next++;
        if (r >= rows.size()) return;
        Row& row = rows[r];
        const Patch& p = patches[static_cast<std::size_t>(row.patch)];
        const Vec3 n = row.front ? p.normal : -p.normal;
        GatherOptions go;
        go.exclude_face = p.face;
        go.want_patches = true;
        const GatherResult g = Gather(octree, p.centre, n, go);
        row.sum = g.covered;
        for (const PatchContribution& c : g.patches) {
          const int j = c.front ? index_front[static_cast<std::size_t>(c.patch)]
                                : index_back[static_cast<std::size_t>(c.patch)];
          if (j >= 0 && c.form_factor != 0) row.f.emplace_back(j, c.form_factor);
        }
        ++done;
      }
    } catch (...) {
      failed = true;
      failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  if (options.progress) {
    // The calling thread reports while the others work (and works itself when alone).
    if (threads == 1) {
      std::thread single(work);
      while (done < rows.size() && !failed) {
        options.progress(done, rows.size());
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
      single.join();
    } else {
      while (done < rows.size() && !failed) {
        options.progress(done, rows.size());
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
    options.progress(done, rows.size());
  } else {
    work();
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  const auto t1 = std::chrono::steady_clock::now();

  RadiositySolution out;
  for (const Row& row : rows) {
    out.max_row_sum_error = std::max(out.max_row_sum_error, std::fabs(row.sum - 1.0));
    out.form_factor_entries += row.f.size();
  }
  // Gauss–Seidel.
  std::vector<Vec3> b(rows.size()), e(rows.size()), rho(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Patch& p = patches[static_cast<std::size_t>(rows[r].patch)];
    e[r] = rows[r].front ? p.emission : Vec3(0.0);
    rho[r] = p.reflectance;
    b[r] = e[r];
  }
  auto gathered = [&](std::size_t r) {
    Vec3 h(0.0);
    for (const auto& [j, f] : rows[r].f) h += f * b[static_cast<std::size_t>(j)];
    return h;
  };
  for (int it = 1; it <= options.max_iterations; ++it) {
    for (std::size_t r = 0; r < rows.size(); ++r) b[r] = e[r] + rho[r] * gathered(r);
    double res = 0.0, scale = 0.0;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const Vec3 d = e[r] + rho[r] * gathered(r) - b[r];
      res = std::max({res, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
      scale = std::max(scale, MaxChannel(b[r]));
    }
    out.iterations = it;
    out.residual = scale > 0 ? res / scale : 0.0;
    if (options.progress)
      options.progress(static_cast<std::size_t>(it),
                       static_cast<std::size_t>(options.max_iterations));
    if (out.residual <= options.tolerance) {
      out.converged = true;
      break;
    }
  }
  out.radiosity.assign(patches.size(), SideRadiosity{});
  for (std::size_t r = 0; r < rows.size(); ++r) {
    SideRadiosity& s = out.radiosity[static_cast<std::size_t>(rows[r].patch)];
    (rows[r].front ? s.front : s.back) = b[r];
  }
  const auto t2 = std::chrono::steady_clock::now();
  out.seconds_form_factors = std::chrono::duration<double>(t1 - t0).count();
  out.seconds_solve = std::chrono::duration<double>(t2 - t1).count();
  return out;
}

}  // namespace nusselt::octree
