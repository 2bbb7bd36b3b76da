// localpass/app/irradiance_command.cc
#include "irradiance_command.h"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "files.h"
#include "lit_octree.h"
#include "nusselt/localpass/bounded_gather.h"
#include "nusselt/localpass/render.h"
#include "nusselt/octree/bounds.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/load.h"

namespace nusselt::app {
namespace {

using robust::Vec3;

struct Query {
  Vec3 p, n;
};

[[noreturn]] void Bad(const std::string& file, const std::string& why) {
  throw Error(ErrorCode::kBadFile, file + ": " + why);
}

// Splits nlohmann::json's "... at line L, column C: REASON" into its three parts; false when the
// message does not have that shape. (Hand-parsed: std::regex trips GCC 12's -Wmaybe-uninitialized
// under the sanitizer flags.)
bool SplitJsonPosition(const std::string& what, std::string& line, std::string& column,
                       std::string& reason) {
  const auto digits = [&](std::size_t at, std::string& out) {
    std::size_t end = at;
    while (end < what.size() && what[end] >= '0' && what[end] <= '9') ++end;
    out = what.substr(at, end - at);
    return end;
  };
  const std::size_t l = what.find("at line ");
  if (l == std::string::npos) return false;
  std::size_t at = digits(l + 8, line);
  if (line.empty() || what.compare(at, 9, ", column ") != 0) return false;
  at = digits(at + 9, column);
  if (column.empty() || what.compare(at, 2, ": ") != 0) return false;
  reason = what.substr(at + 2);
  return true;
}

// The points file parsed as JSON; a syntax error is "PATH:LINE: ..." with the column and
// nlohmann::json's reason, a file that stops early says so.
nlohmann::json ParsePoints(const std::string& path) {
  const std::string text = ReadWholeFile(path, "a points file (JSON)");
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    Bad(path,
        "the file is empty (expected a JSON array of points [{\"p\":[x,y,z],"
        "\"n\":[nx,ny,nz]}, ...])");
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.what(): "[json.exception.parse_error.101] parse error at line L, column C: REASON".
    const std::string what = e.what();
    std::string line, column, reason;
    if (!SplitJsonPosition(what, line, column, reason)) Bad(path, "invalid JSON: " + what);
    const std::string where = path + ":" + line + ": ";
    if (e.byte > text.size()) {
      throw Error(ErrorCode::kBadFile,
                  where + "invalid JSON: the file ends in the middle (" + reason + ")");
    }
    throw Error(ErrorCode::kBadFile, where + "invalid JSON at column " + column + ": " + reason);
  } catch (const nlohmann::json::exception& e) {
    // Not a syntax error: a number beyond the range of double ("number overflow parsing '1e400'").
    std::string what = e.what();
    const std::size_t at = what.find("] ");
    Bad(path, "invalid JSON: " + (at == std::string::npos ? what : what.substr(at + 2)));
  }
}

std::vector<Query> ReadPoints(const std::string& path) {
  const nlohmann::json j = ParsePoints(path);
  if (!j.is_array())
    Bad(path, "expected an array of points [{\"p\":[x,y,z],\"n\":[nx,ny,nz]}, ...]");
  std::vector<Query> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& q = j[i];
    const std::string where = "point " + std::to_string(i) + ": ";
    if (!q.is_object()) Bad(path, where + "expected an object {\"p\":[x,y,z],\"n\":[nx,ny,nz]}");
    // "pixel" and "H": the PREFIX.points.json of `nusselt render --write-points`, read as points.
    for (const auto& [key, value] : q.items()) {
      if (key != "p" && key != "n" && key != "pixel" && key != "H") {
        Bad(path, where + "unknown key \"" + key + "\"");
      }
    }
    const auto vec = [&](const char* key) {
      if (!q.contains(key)) Bad(path, where + "missing \"" + key + "\"");
      const nlohmann::json& a = q[key];
      if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() ||
          !a[2].is_number()) {
        Bad(path, where + "\"" + key + "\" must be an array of 3 numbers");
      }
      const Vec3 v(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
        Bad(path, where + "\"" + key + "\" is not finite");
      }
      return v;
    };
    Query query{vec("p"), vec("n")};
    if (query.n.x == 0.0 && query.n.y == 0.0 && query.n.z == 0.0)
      Bad(path, where + "\"n\" is zero");
    out.push_back(query);
  }
  return out;
}

using json = nlohmann::ordered_json;

[[noreturn]] void BadOption(const std::string& why) { throw Error(ErrorCode::kBadOption, why); }

json Vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

// The gather chosen (irradiance_command.h), as one call per point.
enum class Mode { kBruteForce, kExact, kBounded };

}  // namespace

int RunIrradiance(const IrradianceCommandOptions& options) {
  // Options first (cheap), then the files, then the expensive passes.
  if (options.brute_force) {
    if (options.tolerance) BadOption("--tolerance applies to the octree pass, not --brute-force");
    if (!options.bound.empty()) BadOption("--bound applies to the octree pass, not --brute-force");
    if (!options.stop.empty()) BadOption("--stop applies to the octree pass, not --brute-force");
  } else {
    if (options.fragments) BadOption("--fragments needs --brute-force");
    if (options.cull_backfaces) BadOption("--cull-backfaces needs --brute-force");
  }
  const double tolerance = options.tolerance.value_or(0.0);
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", tolerance);
    BadOption(std::string("--tolerance must be finite and >= 0, not ") + text);
  }
  const std::string bound_name = options.bound.empty() ? "conservative" : options.bound;
  const std::string stop_name = options.stop.empty() ? "guaranteed" : options.stop;
  const std::optional<octree::BoundKind> bound = octree::ParseBoundKind(bound_name);
  if (!bound) BadOption("--bound: '" + bound_name + "' is not eq7, eq8 or conservative");
  const std::optional<localpass::StopRule> stop = localpass::ParseStopRule(stop_name);
  if (!stop) BadOption("--stop: '" + stop_name + "' is not paper or guaranteed");
  if (options.direct && !options.solution.empty()) {
    BadOption("--direct and --solution exclude each other");
  }
  if (options.threads < 0) BadOption("--threads must be >= 0");
  const Mode mode = options.brute_force ? Mode::kBruteForce
                    : tolerance == 0.0  ? Mode::kExact
                                        : Mode::kBounded;

  // A points file that cannot be read is reported before the scene is loaded (which can take long).
  CheckReadableFile(options.points, "a points file (JSON)");
  if (!options.solution.empty()) CheckReadableFile(options.solution, "a solution file (JSON)");
  const auto prep_start = std::chrono::steady_clock::now();
  const scene::Scene scene = LoadSceneFromArguments(options.scene_args);
  const std::vector<Query> points = ReadPoints(options.points);

  // The radiosity (lit_octree.h); brute force with --direct needs no octree.
  std::optional<LitOctree> lit;
  if (mode != Mode::kBruteForce || !options.direct) {
    LightOptions light;
    light.octree = options.octree;
    light.solution = options.solution;
    light.direct = options.direct;
    light.threads = options.threads;
    const bool tty = isatty(fileno(stderr)) != 0;
    light.progress = [tty](std::size_t done, std::size_t total) {
      if (!tty) return;
      std::fprintf(stderr, "\rnusselt irradiance: global pass %zu/%zu", done, total);
      if (done == total) std::fprintf(stderr, "\n");
    };
    lit = LightOctree(scene, light);
  }
  std::shared_ptr<const scene::ExactScene> exact;
  std::unique_ptr<localpass::OctreeGather> octree_gather;
  localpass::BoundedOptions bo;
  bo.tolerance = tolerance;
  bo.bound = *bound;
  bo.stop = *stop;
  switch (mode) {
    case Mode::kBruteForce:
      exact = BruteForceScene(scene, lit ? lit->octree.get() : nullptr);
      break;
    case Mode::kExact:
      octree_gather = std::make_unique<localpass::OctreeGather>(lit->octree);
      break;
    case Mode::kBounded:
      break;
  }
  scene::IrradianceOptions io;
  io.cull_backfaces = options.cull_backfaces;
  io.want_fragments = options.fragments;
  const double seconds_preparation =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - prep_start).count();

  const bool progress = points.size() >= 20 && isatty(fileno(stderr));
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  json results = json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i].p;
    const Vec3& n = points[i].n;
    json o;
    try {
      if (mode == Mode::kBruteForce) {
        const scene::PointIrradiance r = scene::Irradiance(*exact, p, n, io);
        o["H"] = Vec(r.H);
        o["covered"] = r.covered;
        o["patches_projected"] = r.patches_projected;
        o["fully_covered"] = r.fully_covered;
        o["voxels_projected"] = 0;
        o["voxels_covered"] = 0;
        if (options.fragments) {
          json f = json::array();
          for (const scene::FaceFragment& g : r.fragments) {
            f.push_back({{"face", g.face},
                         {"front", g.front},
                         {"solid_angle", g.solid_angle},
                         {"form_factor", g.form_factor}});
          }
          o["fragments"] = std::move(f);
        }
      } else if (mode == Mode::kExact) {
        const localpass::GatherResult r = octree_gather->Irradiance(p, n, -1);
        o["H"] = Vec(r.H);
        o["covered"] = r.stats.covered;
        // GatherStats holds counts as doubles (means over a pixel's samples); one point: integers.
        o["patches_projected"] = static_cast<std::size_t>(r.stats.patches_projected);
        o["fully_covered"] = r.stats.fully_covered;
        o["voxels_projected"] = static_cast<std::size_t>(r.stats.voxels_projected);
        o["voxels_covered"] = static_cast<std::size_t>(r.stats.voxels_covered);
      } else {
        const localpass::BoundedResult r = localpass::BoundedIrradiance(*lit->octree, p, n, bo);
        o["H"] = Vec(r.H);
        o["covered"] = r.covered;
        o["patches_projected"] = r.patches_projected;
        o["fully_covered"] = r.fully_covered;
        o["voxels_projected"] = r.voxels_projected;
        o["voxels_covered"] = r.voxels_covered;
        o["H_proj"] = Vec(r.H_proj);
        o["remaining"] = Vec(r.remaining);
        o["exhausted"] = r.exhausted;
        o["bound_total"] = r.bound_total;
        o["bound_projected"] = r.bound_projected;
        o["contributed"] = r.contributed;
        o["bound_violations"] = r.bound_violations;
      }
    } catch (const Error& e) {
      throw Error(e.code(), options.points + ": point " + std::to_string(i) + ": " + e.what());
    }
    results.push_back(std::move(o));
    const auto now = std::chrono::steady_clock::now();
    if (progress && (now - last > std::chrono::milliseconds(250) || i + 1 == points.size())) {
      last = now;
      std::fprintf(stderr, "\rnusselt irradiance: %zu/%zu points, %.1f s", i + 1, points.size(),
                   std::chrono::duration<double>(now - start).count());
      if (i + 1 == points.size()) std::fprintf(stderr, "\n");
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  json out;
  out["scene"] = scene.source;
  out["polygons"] = scene.faces.size();
  out["gather"] = mode == Mode::kBruteForce ? "brute-force"
                  : mode == Mode::kExact    ? "exact"
                                            : "bounded";
  out["tolerance"] = mode == Mode::kBruteForce ? json(nullptr) : json(tolerance);
  out["bound"] = mode == Mode::kBounded ? json(bound_name) : json(nullptr);
  out["stop"] = mode == Mode::kBounded ? json(stop_name) : json(nullptr);
  out["direct"] = options.direct;
  out["patches"] = lit ? json(lit->octree->patches().size()) : json(nullptr);
  out["voxels"] = lit ? json(lit->octree->voxels().size()) : json(nullptr);
  if (lit) {
    out["octree"] = {{"max_patch_size", lit->params.max_patch_size},
                     {"energy_threshold", lit->params.energy_threshold},
                     {"max_level", lit->params.max_level}};
  }
  out["global_pass"] = lit ? lit->global : json(nullptr);
  out["seconds_preparation"] = seconds_preparation;
  out["seconds"] = seconds;
  out["seconds_per_point"] = points.empty() ? 0.0 : seconds / static_cast<double>(points.size());
  out["points"] = std::move(results);
  std::cout << out.dump() << "\n";
  std::cout.flush();
  if (!std::cout) throw Error(ErrorCode::kBadFile, "stdout: write error");
  return 0;
}

}  // namespace nusselt::app
