// bench/src/curves/curves_command.cc — `nusselt-bench curves` (curves_command.h).
#include "curves_command.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "error_stats.h"
#include "monte_carlo.h"
#include "nusselt/localpass/bounded_gather.h"
#include "nusselt/localpass/camera.h"
#include "nusselt/localpass/image.h"
#include "nusselt/localpass/raycast.h"
#include "nusselt/localpass/render.h"
#include "nusselt/octree/bounds.h"
#include "nusselt/octree/gather.h"
#include "nusselt/octree/octree.h"
#include "nusselt/octree/radiosity.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/load.h"

#ifndef NUSSELT_BENCH_BUILD
#define NUSSELT_BENCH_BUILD "unknown"
#endif
#ifndef NUSSELT_BENCH_REPORT_SCRIPT
#define NUSSELT_BENCH_REPORT_SCRIPT ""
#endif

namespace nusselt::bench {
namespace {

using json = nlohmann::ordered_json;
using localpass::Frame;
using localpass::PixelResult;
using Clock = std::chrono::steady_clock;

// --quick (curves_command.h says why these): the image, and the octree's parameters as multiples
// of OctreeParams' defaults.
constexpr int kQuickWidth = 12, kQuickHeight = 9;
constexpr double kQuickPatchSizeFactor = 4.0, kQuickEnergyThresholdFactor = 16.0;

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// ---- Option lists ----

// "a,b,c" as finite numbers >= 0; returns the reason it is not, or "".
std::string ParseTolerances(const std::string& text, std::vector<double>* out) {
  out->clear();
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    double v = 0.0;
    const auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || p != item.data() + item.size() || !std::isfinite(v) ||
        v < 0.0) {
      return "'" + item + "' is not a tolerance (a finite number >= 0)";
    }
    out->push_back(v);
    start = comma + 1;
  }
  return "";
}

std::string ParseRays(const std::string& text, std::vector<int>* out) {
  out->clear();
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    int v = 0;
    const auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    const int m = static_cast<int>(std::lround(std::sqrt(std::max(v, 0))));
    if (item.empty() || ec != std::errc() || p != item.data() + item.size() || v < 1 ||
        m * m != v || v > 1 << 20) {
      return "'" + item + "' is not a ray count (a square m^2, 1 <= m <= 1024)";
    }
    out->push_back(v);
    start = comma + 1;
  }
  return "";
}

struct Method {
  octree::BoundKind bound;
  localpass::StopRule stop;
  std::string name;  // BOUND:STOP
};

std::string ParseMethod(const std::string& text, Method* m) {
  const std::size_t colon = text.find(':');
  const std::optional<octree::BoundKind> b =
      octree::ParseBoundKind(std::string_view(text).substr(0, colon));
  const std::optional<localpass::StopRule> s =
      colon == std::string::npos
          ? std::nullopt
          : localpass::ParseStopRule(std::string_view(text).substr(colon + 1));
  if (!b || !s) {
    return "'" + text + "' is not BOUND:STOP (BOUND eq7, eq8 or conservative; STOP paper or " +
           "guaranteed)";
  }
  *m = Method{*b, *s, text};
  return "";
}

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    items.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return items;
}

// ---- Progress on stderr (a terminal only) ----

class Progress {
 public:
  explicit Progress(int stages) : stages_(stages), on_(isatty(fileno(stderr)) != 0) {}
  // Starts stage `label` (counted from 1).
  void Stage(const std::string& label) {
    ++stage_;
    label_ = label;
    stage_start_ = Clock::now();
    if (!on_) return;
    std::fprintf(stderr, "\r\033[K[%d/%d] %s", stage_, stages_, label_.c_str());
    std::fflush(stderr);
  }
  // The stage's bar with its ETA, and the whole run's elapsed time.
  void operator()(std::size_t done, std::size_t total) {
    if (!on_ || total == 0) return;
    const double s = Since(stage_start_),
                 f = static_cast<double>(done) / static_cast<double>(total);
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(f * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '-');
    const double eta = done > 0 ? s * (1.0 - f) / f : 0.0;
    std::fprintf(stderr, "\r\033[K[%d/%d] %s [%s] %3.0f%% ETA %.0f s (run %.0f s)", stage_, stages_,
                 label_.c_str(), bar.c_str(), 100.0 * f, eta, Since(start_));
    std::fflush(stderr);
  }
  void Done() {
    if (on_) std::fprintf(stderr, "\r\033[K%d stages in %.1f s\n", stages_, Since(start_));
  }
  // Empty when stderr is not a terminal: localpass::Render then runs the calling thread as a
  // worker instead of polling every 100 ms, which would round every frame's time up to a multiple
  // of 0.1 s (the Monte Carlo frames of a small image take less than that).
  std::function<void(std::size_t, std::size_t)> Callback() {
    if (!on_) return {};
    return [this](std::size_t d, std::size_t t) { (*this)(d, t); };
  }

 private:
  int stages_ = 0, stage_ = 0;
  bool on_ = false;
  std::string label_;
  Clock::time_point start_ = Clock::now(), stage_start_ = Clock::now();
};

// ---- Where the time goes ----

// Wall time per stage, in the order run; the stages of one kind (every error-bounded frame, every
// Monte Carlo frame, ...) also summed under their group, for run.json and the summary line.
class StageTimes {
 public:
  // Starts stage `name` of group `group`, ending the one before.
  void Start(const std::string& group, const std::string& name) {
    End();
    group_ = group;
    name_ = name;
    start_ = Clock::now();
    open_ = true;
  }
  void End() {
    if (!open_) return;
    const double s = Since(start_);
    stages_.push_back({{"group", group_}, {"stage", name_}, {"seconds", s}});
    auto it = std::find_if(groups_.begin(), groups_.end(),
                           [&](const auto& g) { return g.first == group_; });
    if (it == groups_.end()) {
      groups_.emplace_back(group_, std::make_pair(s, 1));
    } else {
      it->second.first += s;
      ++it->second.second;
    }
    open_ = false;
  }
  json Stages() const { return stages_; }
  json Groups() const {
    json g = json::array();
    for (const auto& [name, v] : groups_) {
      g.push_back({{"group", name}, {"seconds", v.first}, {"stages", v.second}});
    }
    return g;
  }
  // "global pass 12.3 s, exact pass 1.2 s, error-bounded passes (12) 30.1 s, ..."
  std::string Line() const {
    std::string line;
    for (const auto& [name, v] : groups_) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s%s%s %.1f s", line.empty() ? "" : ", ", name.c_str(),
                    v.second > 1 ? (" (" + std::to_string(v.second) + ")").c_str() : "", v.first);
      line += buf;
    }
    return line;
  }

 private:
  json stages_ = json::array();
  std::vector<std::pair<std::string, std::pair<double, int>>> groups_;
  std::string group_, name_;
  Clock::time_point start_ = Clock::now();
  bool open_ = false;
};

// ---- The frame's figures ----

std::vector<Vec3> Image(const Frame& f) {
  std::vector<Vec3> b(f.pixels.size());
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = f.pixels[i].B;
  return b;
}

struct FrameFigures {
  double patches_mean = 0.0, voxels_mean = 0.0, tightness = 0.0;
  std::size_t hits = 0;
};

FrameFigures Figures(const Frame& f) {
  FrameFigures r;
  double pp = 0.0, vp = 0.0, contributed = 0.0, bound = 0.0;
  for (const PixelResult& p : f.pixels) {
    if (!p.hit) continue;
    ++r.hits;
    pp += p.stats.patches_projected;
    vp += p.stats.voxels_projected;
    contributed += p.stats.contributed;
    bound += p.stats.bound_projected;
  }
  const double n = std::max<double>(1.0, static_cast<double>(r.hits));
  r.patches_mean = pp / n;
  r.voxels_mean = vp / n;
  r.tightness = bound > 0.0 ? contributed / bound : 0.0;
  return r;
}

std::string HeatMap(const std::vector<double>& map, int w, int h) {
  std::vector<double> v(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) v[i] = std::max(map[i], 0.0);
  return localpass::EncodeHeatMapPng(v, w, h);
}

struct Lit {
  std::shared_ptr<const octree::Octree> octree;
  octree::RadiositySolution solution;
  double seconds_build = 0.0;
};

Lit Solve(const scene::Scene& scene, const octree::OctreeParams& params, int threads,
          Progress* progress) {
  Lit lit;
  const Clock::time_point t = Clock::now();
  const octree::Octree built = octree::Octree::Build(scene, params);
  octree::RadiosityOptions ro;
  ro.threads = threads;
  if (progress != nullptr) ro.progress = progress->Callback();
  lit.solution = octree::SolveRadiosity(built, ro);
  lit.octree = std::make_shared<const octree::Octree>(built.Rebuilt(lit.solution.radiosity));
  lit.seconds_build = Since(t);
  return lit;
}

Frame RenderWith(const scene::Scene& scene, const localpass::Raycaster& raycaster,
                 const localpass::PinholeCamera& camera, const localpass::Gather& gather,
                 int threads, Progress* progress) {
  localpass::RenderOptions ro;
  ro.threads = threads;
  if (progress != nullptr) ro.progress = progress->Callback();
  return localpass::Render(scene, raycaster, camera, gather, ro);
}

// Bound study: C(x, v) / bound of each kind for every leaf the exact gather projects at every
// stride-th pixel sample. Ratio per leaf: the largest over channels with a positive bound of
// C_c / bound_c (a leaf with a zero bound in every channel is left out: it contributes 0 under a
// true bound, and eq. 8 cannot be judged on it).
std::string BoundStudy(const octree::Octree& lit, const Frame& exact, int stride,
                       const std::vector<octree::BoundKind>& kinds, json* summary) {
  std::vector<std::pair<Vec3, Vec3>> points;
  for (std::size_t i = 0; i < exact.pixels.size(); i += static_cast<std::size_t>(stride)) {
    for (const localpass::PointSample& s : exact.pixels[i].samples) points.emplace_back(s.p, s.n);
  }
  std::string csv = "bound,ratio\n";
  std::map<octree::BoundKind, std::vector<double>> ratios;
  octree::GatherOptions go;
  go.want_voxels = true;
  for (const auto& [x, n] : points) {
    const octree::GatherResult g = octree::Gather(lit, x, n, go);
    for (const octree::VoxelContribution& c : g.voxels) {
      for (octree::BoundKind kind : kinds) {
        const Vec3 b = octree::VoxelBound(lit, c.voxel, x, n, kind);
        double r = -1.0;
        for (int k = 0; k < 3; ++k) {
          if (b[k] > 0.0) r = std::max(r, c.H[k] / b[k]);
        }
        if (r >= 0.0) ratios[kind].push_back(r);
      }
    }
  }
  *summary = json::object();
  (*summary)["points"] = points.size();
  for (octree::BoundKind kind : kinds) {
    std::vector<double>& r = ratios[kind];
    for (double v : r) csv += std::string(octree::BoundName(kind)) + "," + Num(v) + "\n";
    std::sort(r.begin(), r.end());
    json s;
    s["voxels"] = r.size();
    double sum = 0.0;
    std::size_t over = 0;
    for (double v : r) {
      sum += v;
      if (v > 1.0) ++over;
    }
    s["mean"] = r.empty() ? 0.0 : sum / static_cast<double>(r.size());
    s["median"] = r.empty() ? 0.0 : r[r.size() / 2];
    s["max"] = r.empty() ? 0.0 : r.back();
    s["exceeding"] = over;  // leaves whose contribution exceeded the "bound"
    (*summary)[std::string(octree::BoundName(kind))] = s;
  }
  return csv;
}

}  // namespace

int ParseCurvesArgs(int argc, char** argv, CurvesOptions* o) {
  CLI::App app{
      "nusselt-bench curves: the paper's tolerance curves (figure 7) beside a Monte Carlo "
      "gather at equal time, the bound study and the scaling of the local pass, as a "
      "report",
      "nusselt-bench curves"};
  std::string tolerances, methods, rays;
  app.add_option("scene", o->scene, "Scene file (OBJ); default: --builtin living-room");
  app.add_option("--builtin", o->builtin, "Built-in scene NAME (living-room)");
  app.add_option("--width", o->width, "Image width in pixels (default 160; --quick 12)")
      ->check(CLI::Range(1, 8192));
  app.add_option("--height", o->height, "Image height in pixels (default 120; --quick 9)")
      ->check(CLI::Range(1, 8192));
  app.add_option("--tolerances", tolerances,
                 "Comma-separated tolerances (default 0.01,0.02,0.05,0.1,0.2,0.3,0.5)");
  app.add_option("--methods", methods,
                 "Comma-separated BOUND:STOP (default eq7:paper,eq8:paper,conservative:paper,"
                 "conservative:guaranteed)");
  app.add_option("--mc-rays", rays,
                 "Comma-separated Monte Carlo rays per point, squares (default 4,16,...,4096)");
  app.add_option("--max-patch-size", o->max_patch_size,
                 "Largest patch diagonal in scene units (default: the octree's, 1; --quick 4)")
      ->check(CLI::PositiveNumber);
  app.add_option("--energy-threshold", o->energy_threshold,
                 "The octree's eq. 6 threshold (default: the octree's, 20; --quick 320)")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", o->threads, "Threads (default 0: all hardware threads)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--out", o->out, "Output folder DIR (created when missing)")->required();
  app.add_flag("--quick", o->quick, "Small image, fewer tolerances and ray counts (CI)");
  bool no_report = false, no_microbench = false;
  app.add_flag("--no-report", no_report, "Do not run bench/report/report.py");
  app.add_flag("--no-microbench", no_microbench, "Do not run the micro-benchmarks");
  try {
    app.parse(argc, argv);
    std::string why;
    if (!tolerances.empty() && !(why = ParseTolerances(tolerances, &o->tolerances)).empty()) {
      throw CLI::ValidationError("--tolerances", why);
    }
    if (!rays.empty() && !(why = ParseRays(rays, &o->mc_rays)).empty()) {
      throw CLI::ValidationError("--mc-rays", why);
    }
    if (!methods.empty()) {
      for (const std::string& item : SplitCommas(methods)) {
        Method m;
        if (!(why = ParseMethod(item, &m)).empty()) throw CLI::ValidationError("--methods", why);
        o->methods.push_back(item);
      }
    }
    if (!o->scene.empty() && !o->builtin.empty()) {
      throw CLI::ValidationError("scene", "give either a SCENE or --builtin NAME, not both");
    }
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  o->report = !no_report;
  o->microbench = !no_microbench;
  return -1;
}

int RunCurves(const CurvesOptions& opt) {
  const Clock::time_point run_start = Clock::now();
  CurvesOptions o = opt;
  if (o.width == 0) o.width = o.quick ? kQuickWidth : 160;
  if (o.height == 0) o.height = o.quick ? kQuickHeight : 120;
  if (o.tolerances.empty()) {
    o.tolerances = o.quick ? std::vector<double>{0.1, 0.2, 0.5}
                           : std::vector<double>{0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5};
  }
  if (o.methods.empty()) {
    o.methods = {"eq7:paper", "eq8:paper", "conservative:paper", "conservative:guaranteed"};
  }
  if (o.mc_rays.empty()) {
    o.mc_rays = o.quick ? std::vector<int>{16, 64, 256, 1024, 4096, 16384, 65536}
                        : std::vector<int>{4, 16, 64, 256, 1024, 4096};
  }
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<Method> methods;
  for (const std::string& m : o.methods) {
    Method parsed;
    const std::string why = ParseMethod(m, &parsed);
    if (!why.empty()) throw Error(ErrorCode::kBadOption, "--methods: " + why);
    methods.push_back(parsed);
  }
  // The octree (the defaults of OctreeParams but the patch size) and the patch sizes of the
  // scaling study: twice and half the size (octree.h: the lattice spacing is the largest power of
  // two <= size / sqrt(3), so each step halves or doubles it).
  octree::OctreeParams defaults;
  if (o.max_patch_size > 0.0) {
    defaults.max_patch_size = o.max_patch_size;
  } else if (o.quick) {
    defaults.max_patch_size *= kQuickPatchSizeFactor;
  }
  if (o.energy_threshold > 0.0) {
    defaults.energy_threshold = o.energy_threshold;
  } else if (o.quick) {
    defaults.energy_threshold *= kQuickEnergyThresholdFactor;
  }
  const octree::OctreeParams paper_params;  // the full report's octree, for the report's note
  const double size = defaults.max_patch_size;
  const std::vector<double> scaling_sizes = o.quick
                                                ? std::vector<double>{2.0 * size, size}
                                                : std::vector<double>{2.0 * size, size, 0.5 * size};
  const int scaling_w = o.quick ? 4 : 32, scaling_h = o.quick ? 3 : 24;
  const int stride = o.quick ? 5 : 37;  // bound study: every stride-th pixel (odd: not one column)

  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(o.out) / "error_maps", ec);
  if (ec)
    throw Error(ErrorCode::kBadFile, o.out + ": cannot create the output folder: " + ec.message());

  const std::string source =
      !o.scene.empty() ? o.scene
                       : "builtin:" + (o.builtin.empty() ? std::string("living-room") : o.builtin);
  const scene::Scene scene = scene::LoadScene(source, {});
  if (!scene.camera) throw Error(ErrorCode::kBadFile, source + ": the scene has no camera");

  const int stages = 2 + static_cast<int>(methods.size() * o.tolerances.size() + o.mc_rays.size()) +
                     1 + 3 * static_cast<int>(scaling_sizes.size());
  Progress progress(stages);
  StageTimes timing;
  json run;
  run["command"] = o.command_line;
  run["scene"] = source;
  run["faces"] = scene.faces.size();
  run["width"] = o.width;
  run["height"] = o.height;
  run["threads"] = threads;
  run["hardware_threads"] = std::thread::hardware_concurrency();
  run["build"] = NUSSELT_BENCH_BUILD;
  run["quick"] = o.quick;
  run["tolerances"] = o.tolerances;
  run["methods"] = o.methods;
  run["mc_rays"] = o.mc_rays;

  // 1. The global solution.
  progress.Stage("global pass");
  timing.Start("global pass", "global pass");
  const Lit lit = Solve(scene, defaults, threads, &progress);
  const std::size_t patch_count = lit.octree->patches().size();
  run["octree"] = {{"max_patch_size", defaults.max_patch_size},
                   {"energy_threshold", defaults.energy_threshold},
                   {"default_max_patch_size", paper_params.max_patch_size},
                   {"default_energy_threshold", paper_params.energy_threshold},
                   {"max_level", defaults.max_level},
                   {"patches", patch_count},
                   {"voxels", lit.octree->voxels().size()},
                   {"leaves", lit.octree->leaf_count()},
                   {"depth", lit.octree->depth()}};
  run["radiosity"] = {{"iterations", lit.solution.iterations},
                      {"residual", lit.solution.residual},
                      {"converged", lit.solution.converged},
                      {"max_row_sum_error", lit.solution.max_row_sum_error},
                      {"seconds_form_factors", lit.solution.seconds_form_factors},
                      {"seconds_solve", lit.solution.seconds_solve},
                      {"seconds_total", lit.seconds_build}};

  const localpass::Raycaster raycaster(scene.faces);
  const localpass::PinholeCamera camera(*scene.camera, o.width, o.height);

  // 2. The exact image.
  progress.Stage("exact pass");
  timing.Start("exact pass", "exact pass");
  const localpass::OctreeGather exact_gather(lit.octree);
  const Frame exact = RenderWith(scene, raycaster, camera, exact_gather, threads, &progress);
  const std::vector<Vec3> exact_b = Image(exact);
  const FrameFigures exact_fig = Figures(exact);
  run["exact"] = {{"seconds", exact.seconds},
                  {"pixels_hit", exact_fig.hits},
                  {"patches_projected_mean", exact_fig.patches_mean},
                  {"voxels_projected_mean", exact_fig.voxels_mean}};

  std::vector<std::pair<std::string, std::string>> files;
  {
    localpass::RgbImage img(o.width, o.height);
    for (int r = 0; r < o.height; ++r) {
      for (int c = 0; c < o.width; ++c) img.at(c, r) = exact.at(c, r).B;
    }
    files.emplace_back((std::filesystem::path(o.out) / "exact.png").string(),
                       localpass::EncodeTonemappedPng(img, 0.0));
  }

  // 3. The error-bounded pass per method and tolerance; the error map at the tolerance nearest 0.2.
  std::size_t map_tol = 0;
  for (std::size_t i = 0; i < o.tolerances.size(); ++i) {
    if (std::abs(o.tolerances[i] - 0.2) < std::abs(o.tolerances[map_tol] - 0.2)) map_tol = i;
  }
  std::vector<CurveRow> rows;
  std::vector<TimeRow> times;
  for (const Method& m : methods) {
    for (std::size_t i = 0; i < o.tolerances.size(); ++i) {
      const double tol = o.tolerances[i];
      progress.Stage(m.name + " tolerance " + Num(tol));
      timing.Start("error-bounded passes", m.name + " tolerance " + Num(tol));
      localpass::BoundedOptions bo;
      bo.tolerance = tol;
      bo.bound = m.bound;
      bo.stop = m.stop;
      const localpass::BoundedGather gather(lit.octree, bo);
      const Frame f = RenderWith(scene, raycaster, camera, gather, threads, &progress);
      const std::vector<double> map = RelativeErrorMap(Image(f), exact_b);
      const ErrorStats e = Summarise(map);
      const FrameFigures fig = Figures(f);
      CurveRow row;
      row.bound = std::string(octree::BoundName(m.bound));
      row.stop = std::string(localpass::StopRuleName(m.stop));
      row.tolerance = tol;
      row.patches_projected_mean = fig.patches_mean;
      row.patches_projected_fraction = fig.patches_mean / static_cast<double>(patch_count);
      row.voxels_projected_mean = fig.voxels_mean;
      row.max_rel_error = e.max;
      row.mean_rel_error = e.mean;
      row.p99_rel_error = e.p99;
      row.seconds = f.seconds;
      row.bound_tightness = fig.tightness;
      rows.push_back(row);
      times.push_back(TimeRow{m.name, tol, f.seconds, e.max, e.mean, e.p99});
      if (i == map_tol) {
        files.emplace_back(
            (std::filesystem::path(o.out) / "error_maps" / (row.bound + "_" + row.stop + ".png"))
                .string(),
            HeatMap(map, o.width, o.height));
      }
    }
  }
  run["error_map_tolerance"] = o.tolerances[map_tol];

  // 4. Monte Carlo at growing N.
  for (std::size_t i = 0; i < o.mc_rays.size(); ++i) {
    const int n = o.mc_rays[i];
    progress.Stage("monte-carlo " + std::to_string(n) + " rays");
    timing.Start("monte carlo", "monte-carlo " + std::to_string(n) + " rays");
    const MonteCarloGather gather(lit.octree, n);
    // No progress callback even on a terminal: these frames are short, and Render's 100-ms polling
    // would round their times up (Progress::Callback).
    const Frame f = RenderWith(scene, raycaster, camera, gather, threads, nullptr);
    const std::vector<double> map = RelativeErrorMap(Image(f), exact_b);
    const ErrorStats e = Summarise(map);
    times.push_back(
        TimeRow{"monte-carlo", static_cast<double>(n), f.seconds, e.max, e.mean, e.p99});
    if (i + 1 == o.mc_rays.size()) {
      files.emplace_back((std::filesystem::path(o.out) / "error_maps" /
                          ("monte-carlo_" + std::to_string(n) + ".png"))
                             .string(),
                         HeatMap(map, o.width, o.height));
    }
  }

  // 5. The bound study.
  progress.Stage("bound study");
  timing.Start("bound study", "bound study");
  json bounds;
  const Clock::time_point tb = Clock::now();
  const std::string ratios_csv = BoundStudy(
      *lit.octree, exact, stride,
      {octree::BoundKind::kEq7, octree::BoundKind::kEq8, octree::BoundKind::kConservative},
      &bounds);
  bounds["stride"] = stride;
  bounds["seconds"] = Since(tb);
  run["bound_study"] = bounds;

  // 6. Scaling: seconds per pixel and patches projected as the patch count grows.
  std::string scaling_csv =
      "max_patch_size,patches,pass,seconds_per_pixel,patches_projected_mean\n";
  json scaling = json::array();
  const localpass::PinholeCamera small(*scene.camera, scaling_w, scaling_h);
  for (double s : scaling_sizes) {
    octree::OctreeParams p = defaults;
    p.max_patch_size = s;
    progress.Stage("scaling: global pass at patch size " + Num(s));
    timing.Start("scaling", "global pass at patch size " + Num(s));
    const Lit l = s == size ? lit : Solve(scene, p, threads, &progress);
    const double pixels = static_cast<double>(scaling_w) * scaling_h;
    progress.Stage("scaling: exact at patch size " + Num(s));
    timing.Start("scaling", "exact at patch size " + Num(s));
    const localpass::OctreeGather ex(l.octree);
    const Frame fe = RenderWith(scene, raycaster, small, ex, threads, &progress);
    progress.Stage("scaling: conservative:guaranteed 0.2 at patch size " + Num(s));
    timing.Start("scaling", "conservative:guaranteed 0.2 at patch size " + Num(s));
    localpass::BoundedOptions bo;
    bo.tolerance = 0.2;
    const localpass::BoundedGather bg(l.octree, bo);
    const Frame fb = RenderWith(scene, raycaster, small, bg, threads, &progress);
    const std::size_t np = l.octree->patches().size();
    // Seconds per pixel on one thread: wall time times threads over pixels.
    for (const auto& [pass, f] :
         {std::pair<std::string, const Frame*>{"exact", &fe},
          std::pair<std::string, const Frame*>{"conservative:guaranteed:0.2", &fb}}) {
      const double spp = f->seconds * threads / pixels;
      const double pm = Figures(*f).patches_mean;
      scaling_csv +=
          Num(s) + "," + std::to_string(np) + "," + pass + "," + Num(spp) + "," + Num(pm) + "\n";
      scaling.push_back({{"max_patch_size", s},
                         {"patches", np},
                         {"pass", pass},
                         {"seconds_per_pixel", spp},
                         {"patches_projected_mean", pm},
                         {"global_pass_seconds", l.seconds_build}});
    }
  }
  run["scaling"] = scaling;
  run["scaling_image"] = {scaling_w, scaling_h};
  progress.Done();

  const std::filesystem::path dir(o.out);
  if (o.microbench && o.run_microbench) {
    timing.Start("micro-benchmarks", "micro-benchmarks");
    if (o.run_microbench((dir / "microbench.json").string(), o.quick) != 0) {
      std::fprintf(stderr, "nusselt-bench: error: the micro-benchmarks failed\n");
      return 1;
    }
  }
  timing.End();
  run["stages"] = timing.Stages();
  run["stage_groups"] = timing.Groups();
  run["seconds_total"] = Since(run_start);
  files.emplace_back((dir / "curves.csv").string(), CurvesCsv(rows));
  files.emplace_back((dir / "curves.json").string(), CurvesJson(rows));
  files.emplace_back((dir / "error_vs_time.csv").string(), TimesCsv(times));
  files.emplace_back((dir / "bound_ratios.csv").string(), ratios_csv);
  files.emplace_back((dir / "scaling.csv").string(), scaling_csv);
  files.emplace_back((dir / "run.json").string(), run.dump(2) + "\n");
  localpass::WriteFilesAtomically(files);

  const Clock::time_point report_start = Clock::now();
  if (o.report) {
    // Run without a shell (no quoting of DIR): /usr/bin/python3 SCRIPT DIR.
    std::string python = "/usr/bin/python3", script = NUSSELT_BENCH_REPORT_SCRIPT;
    std::string folder = dir.string();
    char* args[] = {python.data(), script.data(), folder.data(), nullptr};
    pid_t pid = 0;
    int status = -1;
    if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, args, environ) != 0 ||
        waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr,
                   "nusselt-bench: error: the report script failed (%s %s %s); the tables are in "
                   "%s\n",
                   python.c_str(), script.c_str(), folder.c_str(), folder.c_str());
      return 1;
    }
  }
  std::printf("%s: %zu curve rows, %zu Monte Carlo runs, %.1f s\n", dir.string().c_str(),
              rows.size(), o.mc_rays.size(), Since(run_start));
  // Where the time went (also in run.json: stages, stage_groups).
  if (o.report) {
    std::printf("stages: %s, report %.1f s\n", timing.Line().c_str(), Since(report_start));
  } else {
    std::printf("stages: %s\n", timing.Line().c_str());
  }
  return 0;
}

}  // namespace nusselt::bench
