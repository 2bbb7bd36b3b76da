// localpass/app/render_command.cc — `nusselt render` and `nusselt merge` (render_command.h).
#include "render_command.h"

#include "files.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <utility>

#include "lit_octree.h"
#include "nusselt/localpass/bounded_gather.h"
#include "nusselt/localpass/camera.h"
#include "nusselt/localpass/image.h"
#include "nusselt/localpass/raycast.h"
#include "nusselt/localpass/render.h"
#include "nusselt/octree/bounds.h"
#include "nusselt/octree/octree.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/load.h"
#include "scene_args.h"

namespace nusselt::app {
namespace {

using json = nlohmann::ordered_json;
using localpass::Frame;
using localpass::PixelResult;
using robust::Vec3;

[[noreturn]] void BadOption(const std::string& why) { throw Error(ErrorCode::kBadOption, why); }
[[noreturn]] void BadFile(const std::string& path, const std::string& why) {
  throw Error(ErrorCode::kBadFile, path + ": " + why);
}

// "K/N" with 1 <= K <= N.
std::pair<int, int> ParseTile(const std::string& text) {
  const std::size_t slash = text.find('/');
  int k = 0, n = 0;
  const auto num = [](std::string_view s, int* v) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
    return !s.empty() && ec == std::errc() && p == s.data() + s.size();
  };
  if (slash == std::string::npos || !num(std::string_view(text).substr(0, slash), &k) ||
      !num(std::string_view(text).substr(slash + 1), &n)) {
    BadOption("--tile: '" + text + "' is not K/N (band K of N, 1 <= K <= N)");
  }
  if (n < 1 || k < 1 || k > n) {
    BadOption("--tile: " + text + " is out of range (band K of N needs 1 <= K <= N)");
  }
  return {k, n};
}

// The rows of band k of n (1-based) of an image of `height` rows.
std::pair<int, int> BandRows(int k, int n, int height) {
  const auto row = [&](int i) { return static_cast<int>(static_cast<long long>(i) * height / n); };
  return {row(k - 1), row(k)};
}

void CheckOutputFolder(const std::string& prefix) {
  if (prefix.empty()) BadOption("--out: the output prefix is empty");
  const std::filesystem::path p(prefix);
  const std::filesystem::path folder = p.has_parent_path() ? p.parent_path() : ".";
  if (p.has_filename() == false) BadOption("--out: '" + prefix + "' names a folder, not a prefix");
  // The folder must exist (a prefix does not create folders), be a folder and be writable; each
  // output name that is already there must be ours to replace (files.h's policy).
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec)) {
    BadFile(prefix, "the output folder '" + folder.string() + "' does not exist");
  }
  CheckOutputDir(folder.string());
  for (const char* suffix :
       {".png", ".pfm", ".irradiance.pfm", ".patches.png", ".json", ".points.json"}) {
    CheckOutputFile(prefix + suffix);
  }
}

// A progress bar with ETA on stderr (only when it is a terminal).
class ProgressBar {
 public:
  explicit ProgressBar(std::string label)
      : label_(std::move(label)),
        on_(isatty(fileno(stderr)) != 0),
        start_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t done, std::size_t total) {
    if (!on_ || total == 0) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double f = static_cast<double>(done) / static_cast<double>(total);
    const int width = 30, filled = static_cast<int>(f * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '-');
    const double eta = done > 0 ? s * (1.0 - f) / f : 0.0;
    std::fprintf(stderr, "\r%s [%s] %3.0f%% %zu/%zu, %.1f s, ETA %.0f s   ", label_.c_str(),
                 bar.c_str(), 100.0 * f, done, total, s, done > 0 ? eta : 0.0);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool on_;
  std::chrono::steady_clock::time_point start_;
};

json Vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

// ---- Per-pixel results as JSON (tile files) ----

json PixelToJson(const PixelResult& p) {
  const localpass::GatherStats& s = p.stats;
  json samples = json::array();
  for (const localpass::PointSample& q : p.samples) {
    samples.push_back(json::array({q.p.x, q.p.y, q.p.z, q.n.x, q.n.y, q.n.z, q.H.x, q.H.y, q.H.z}));
  }
  return json::array({p.hit ? 1 : 0, p.B.x, p.B.y, p.B.z, p.H.x, p.H.y, p.H.z, s.patches_projected,
                      s.voxels_projected, s.voxels_covered, s.covered, s.fully_covered ? 1 : 0,
                      s.bound_total, s.bound_projected, s.contributed, s.bound_violations,
                      std::move(samples)});
}

PixelResult PixelFromJson(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 17 || !j[16].is_array()) BadFile(path, "malformed pixel entry");
  for (std::size_t k = 0; k < 16; ++k) {
    if (!j[k].is_number()) BadFile(path, "malformed pixel entry");
  }
  PixelResult p;
  const auto d = [&](std::size_t k) { return j[k].get<double>(); };
  p.hit = d(0) != 0.0;
  p.B = Vec3(d(1), d(2), d(3));
  p.H = Vec3(d(4), d(5), d(6));
  localpass::GatherStats& s = p.stats;
  s.patches_projected = d(7);
  s.voxels_projected = d(8);
  s.voxels_covered = d(9);
  s.covered = d(10);
  s.fully_covered = d(11) != 0.0;
  s.bound_total = d(12);
  s.bound_projected = d(13);
  s.contributed = d(14);
  s.bound_violations = d(15);
  for (const json& q : j[16]) {
    if (!q.is_array() || q.size() != 9) BadFile(path, "malformed sample entry");
    const auto e = [&](std::size_t k) {
      if (!q[k].is_number()) BadFile(path, "malformed sample entry");
      return q[k].get<double>();
    };
    p.samples.push_back(localpass::PointSample{Vec3(e(0), e(1), e(2)), Vec3(e(3), e(4), e(5)),
                                               Vec3(e(6), e(7), e(8))});
  }
  return p;
}

// ---- The outputs of a whole frame ----

struct Outputs {
  std::string prefix;
  double exposure = 0.0;
  bool write_points = false;
  bool bounded = false;  // the bound statistics mean something
};

// The figures of PREFIX.json (render_command.h), from the frame and the run's settings.
json Summary(const Frame& f, const json& settings, double seconds, const Outputs& o) {
  std::size_t hit = 0, covered = 0, violating = 0;
  double pp_sum = 0.0, pp_max = 0.0, vp_sum = 0.0, cov_sum = 0.0, tight_sum = 0.0;
  double violations = 0.0;
  std::size_t tight_n = 0;
  for (const PixelResult& p : f.pixels) {
    if (!p.hit) continue;
    ++hit;
    pp_sum += p.stats.patches_projected;
    pp_max = std::max(pp_max, p.stats.patches_projected);
    vp_sum += p.stats.voxels_projected;
    cov_sum += p.stats.covered;
    if (p.stats.fully_covered) ++covered;
    if (p.stats.bound_projected > 0.0) {
      tight_sum += p.stats.contributed / p.stats.bound_projected;
      ++tight_n;
    }
    if (p.stats.bound_violations > 0.0) ++violating;
    violations += p.stats.bound_violations;
  }
  const double pixels = static_cast<double>(f.pixels.size());
  const double hits = std::max<double>(1.0, static_cast<double>(hit));
  json j;
  j["width"] = f.width;
  j["height"] = f.height;
  for (const auto& [key, value] : settings.items()) j[key] = value;
  j["seconds"] = seconds;
  j["seconds_per_pixel"] = seconds / pixels;
  j["pixels_hit"] = hit;
  j["patches_projected_mean"] = pp_sum / hits;
  j["patches_projected_max"] = pp_max;
  j["voxels_projected_mean"] = vp_sum / hits;
  j["covered_mean"] = cov_sum / hits;
  j["fully_covered_fraction"] = static_cast<double>(covered) / hits;
  if (o.bounded) {
    j["bound_tightness"] = tight_n > 0 ? tight_sum / static_cast<double>(tight_n) : 0.0;
    j["bound_violations"] = violating;
    j["bound_violations_voxels_mean"] = violations / hits;
  } else {
    j["bound_tightness"] = nullptr;
    j["bound_violations"] = nullptr;
  }
  return j;
}

void WriteOutputs(const Frame& f, const json& settings, double seconds, const Outputs& o) {
  localpass::RgbImage b(f.width, f.height), h(f.width, f.height);
  std::vector<double> patches(f.pixels.size(), 0.0);
  json points = json::array();
  for (int row = 0; row < f.height; ++row) {
    for (int col = 0; col < f.width; ++col) {
      const PixelResult& p = f.at(col, row);
      b.at(col, row) = p.B;
      h.at(col, row) = p.H;
      patches[static_cast<std::size_t>(row) * f.width + col] = p.stats.patches_projected;
      if (o.write_points) {
        for (const localpass::PointSample& q : p.samples) {
          json e;
          e["pixel"] = json::array({col, row});
          e["p"] = Vec(q.p);
          e["n"] = Vec(q.n);
          e["H"] = Vec(q.H);
          points.push_back(std::move(e));
        }
      }
    }
  }
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back(o.prefix + ".png", localpass::EncodeTonemappedPng(b, o.exposure));
  files.emplace_back(o.prefix + ".pfm", localpass::EncodePfm(b));
  files.emplace_back(o.prefix + ".irradiance.pfm", localpass::EncodePfm(h));
  files.emplace_back(o.prefix + ".patches.png",
                     localpass::EncodeHeatMapPng(patches, f.width, f.height));
  if (o.write_points) files.emplace_back(o.prefix + ".points.json", points.dump() + "\n");
  files.emplace_back(o.prefix + ".json", Summary(f, settings, seconds, o).dump(2) + "\n");
  localpass::WriteFilesAtomically(files);
}

std::string TileName(const std::string& prefix, int k, int n) {
  return prefix + ".tile" + std::to_string(k) + "of" + std::to_string(n) + ".json";
}

}  // namespace

int RunRender(const RenderCommandOptions& o) {
  // Options first (cheap), then the scene, then the expensive passes.
  if (!std::isfinite(o.tolerance) || o.tolerance < 0.0) {
    BadOption("--tolerance must be finite and >= 0");
  }
  if (!std::isfinite(o.exposure)) BadOption("--exposure must be finite");
  if (o.width < 0 || o.height < 0) BadOption("--width and --height must be positive");
  if (o.spp < 1) BadOption("--spp must be at least 1");
  if (o.threads < 0) BadOption("--threads must be >= 0");
  const std::optional<octree::BoundKind> bound = octree::ParseBoundKind(o.bound);
  if (!bound) BadOption("--bound: '" + o.bound + "' is not eq7, eq8 or conservative");
  const std::optional<localpass::StopRule> stop = localpass::ParseStopRule(o.stop);
  if (!stop) BadOption("--stop: '" + o.stop + "' is not paper or guaranteed");
  int tile_k = 1, tile_n = 1;
  if (!o.tile.empty()) std::tie(tile_k, tile_n) = ParseTile(o.tile);
  if (o.direct && !o.solution.empty()) BadOption("--direct and --solution exclude each other");
  scene::Camera cam_override;
  if (!o.camera.empty()) {
    const std::string why = localpass::ParseCamera(o.camera, &cam_override);
    if (!why.empty()) BadOption("--camera: " + why);
  }
  CheckOutputFolder(o.out);

  const auto scene = std::make_shared<const scene::Scene>(LoadSceneFromArguments(o.scene_args));
  scene::RequireFaces(*scene, "nusselt render");
  scene::Camera cam;
  if (!o.camera.empty()) {
    cam = cam_override;
  } else if (scene->camera) {
    cam = *scene->camera;
  } else {
    BadOption(scene->source +
              ": the scene has no camera: give --camera ex,ey,ez,lx,ly,lz,ux,uy,uz,fov");
  }
  // Image size: as given; else the scene camera's (when its view is used); else 160 wide. A
  // missing height keeps the scene camera's aspect ratio, or 4:3.
  const bool own =
      o.camera.empty() && scene->camera && scene->camera->width > 0 && scene->camera->height > 0;
  const int width = o.width > 0 ? o.width : (own ? scene->camera->width : 160);
  const double aspect =
      own ? static_cast<double>(scene->camera->height) / scene->camera->width : 0.75;
  const int height =
      o.height > 0
          ? o.height
          : (own && o.width == 0 ? scene->camera->height
                                 : std::max(1, static_cast<int>(std::lround(width * aspect))));
  const localpass::PinholeCamera camera(cam, width, height);
  if (tile_n > height) {
    BadOption("--tile " + o.tile + ": " + std::to_string(tile_n) + " bands for " +
              std::to_string(height) + " rows");
  }
  const localpass::Raycaster raycaster(scene->faces);
  // A camera that sees nothing renders black: refuse it before any expensive pass.
  {
    bool any = false;
    for (int row = 0; row < height && !any; ++row) {
      for (int col = 0; col < width && !any; ++col) {
        const localpass::Ray r = camera.Generate(col, row, 0.5, 0.5);
        any = raycaster.Intersect(r.origin, r.direction).has_value();
      }
    }
    if (!any) {
      throw Error(ErrorCode::kDegenerateInput,
                  "the camera sees no surface of " + scene->source +
                      " (every pixel's ray misses the scene: is the camera outside it, or "
                      "looking away?)");
    }
  }

  // The radiosity to gather: the octree lit by the emission (--direct), by the solution read or
  // by the global pass (lit_octree.h).
  LightOptions light;
  light.octree = o.octree;
  light.solution = o.solution;
  light.direct = o.direct;
  light.threads = o.threads;
  ProgressBar global_bar("nusselt render: global pass");
  light.progress = [&global_bar](std::size_t done, std::size_t total) { global_bar(done, total); };
  const LitOctree lit_octree = LightOctree(*scene, light);
  const std::shared_ptr<const octree::Octree>& lit = lit_octree.octree;
  const octree::OctreeParams& params = lit_octree.params;
  const json& global = lit_octree.global;

  std::unique_ptr<localpass::Gather> gather;
  localpass::BoundedOptions bo;
  bo.tolerance = o.tolerance;
  bo.bound = *bound;
  bo.stop = *stop;
  if (o.brute_force) {
    gather = std::make_unique<localpass::BruteForceGather>(
        BruteForceScene(*scene, o.direct ? nullptr : lit.get()));
  } else if (o.tolerance == 0.0) {
    gather = std::make_unique<localpass::OctreeGather>(lit);
  } else {
    gather = std::make_unique<localpass::BoundedGather>(lit, bo);
  }

  json settings;
  settings["scene"] = scene->source;
  settings["polygons"] = scene->faces.size();
  settings["patches"] = lit->patches().size();
  settings["voxels"] = lit->voxels().size();
  settings["leaves"] = lit->leaf_count();
  settings["octree"] = {{"max_patch_size", params.max_patch_size},
                        {"energy_threshold", params.energy_threshold},
                        {"max_level", params.max_level}};
  settings["gather"] = gather->name();
  settings["tolerance"] = o.tolerance;
  settings["bound"] = gather->name() == "bounded" ? json(o.bound) : json(nullptr);
  settings["stop"] = gather->name() == "bounded" ? json(o.stop) : json(nullptr);
  settings["direct"] = o.direct;
  settings["spp"] = o.spp;
  settings["exposure"] = o.exposure;
  settings["camera"] = {{"eye", Vec(cam.eye)},
                        {"look_at", Vec(cam.look_at)},
                        {"up", Vec(cam.up)},
                        {"vertical_fov_degrees", cam.vertical_fov_degrees}};
  settings["raycast"] = {{"triangles", raycaster.stats().triangles},
                         {"bvh_nodes", raycaster.stats().nodes},
                         {"bvh_depth", raycaster.stats().depth}};
  settings["global_pass"] = global;
  settings["threads"] = o.threads;

  localpass::RenderOptions ro;
  ro.spp = o.spp;
  ro.threads = o.threads;
  std::tie(ro.row_begin, ro.row_end) = BandRows(tile_k, tile_n, height);
  ProgressBar bar("nusselt render");
  ro.progress = [&bar](std::size_t done, std::size_t total) { bar(done, total); };
  const Frame frame = localpass::Render(*scene, raycaster, camera, *gather, ro);

  Outputs out;
  out.prefix = o.out;
  out.exposure = o.exposure;
  out.write_points = o.write_points;
  out.bounded = gather->name() == "bounded";
  if (o.tile.empty()) {
    WriteOutputs(frame, settings, frame.seconds, out);
    std::printf(
        "nusselt render: wrote %s.png, .pfm, .irradiance.pfm, .patches.png%s, .json "
        "(%d x %d, %.2f s)\n",
        o.out.c_str(), o.write_points ? ", .points.json" : "", width, height, frame.seconds);
    return 0;
  }
  json t;
  t["format"] = "nusselt-render-tile";
  t["version"] = 1;
  t["tile"] = tile_k;
  t["tiles"] = tile_n;
  t["width"] = width;
  t["height"] = height;
  t["row_begin"] = frame.row_begin;
  t["row_end"] = frame.row_end;
  t["exposure"] = o.exposure;
  t["write_points"] = o.write_points;
  t["bounded"] = out.bounded;
  t["settings"] = settings;
  t["seconds"] = frame.seconds;
  json pixels = json::array();
  for (const PixelResult& p : frame.pixels) pixels.push_back(PixelToJson(p));
  t["pixels"] = std::move(pixels);
  const std::string name = TileName(o.out, tile_k, tile_n);
  localpass::WriteFileAtomically(name, t.dump() + "\n");
  std::printf("nusselt render: wrote %s (rows %d-%d of %d, %.2f s)\n", name.c_str(),
              frame.row_begin, frame.row_end - 1, height, frame.seconds);
  return 0;
}

int RunMerge(const MergeCommandOptions& o) {
  if (o.tiles.empty()) BadOption("merge: no tile files given");
  struct Tile {
    std::string path;
    json j;
  };
  std::map<int, Tile> tiles;
  int n = -1;
  json reference;  // the first tile's header (everything but tile, rows, seconds, pixels)
  std::string prefix;
  for (const std::string& path : o.tiles) {
    std::ifstream in(path, std::ios::binary);
    if (!in) BadFile(path, "cannot open the tile file");
    json j;
    try {
      j = json::parse(in);
    } catch (const json::exception& e) {
      BadFile(path, std::string("not a tile file (invalid JSON): ") + e.what());
    }
    if (!j.is_object() || j.value("format", "") != "nusselt-render-tile" ||
        j.value("version", 0) != 1) {
      BadFile(path, "not a nusselt render tile (format nusselt-render-tile, version 1)");
    }
    for (const char* key : {"tile", "tiles", "width", "height", "row_begin", "row_end"}) {
      if (!j.contains(key) || !j[key].is_number_integer())
        BadFile(path, std::string("missing ") + key);
    }
    if (!j.contains("pixels") || !j["pixels"].is_array() || !j.contains("seconds") ||
        !j["seconds"].is_number()) {
      BadFile(path, "missing pixels or seconds");
    }
    json header = j;
    for (const char* key : {"tile", "row_begin", "row_end", "seconds", "pixels"}) header.erase(key);
    // Timings and thread counts may differ between the machines that rendered the bands.
    if (header.contains("settings") && header["settings"].is_object()) {
      header["settings"].erase("threads");
      if (header["settings"].contains("global_pass"))
        header["settings"]["global_pass"].erase("seconds");
    }
    const int k = j["tile"].get<int>();
    if (n < 0) {
      n = j["tiles"].get<int>();
      reference = header;
      const std::string suffix = ".tile" + std::to_string(k) + "of" + std::to_string(n) + ".json";
      if (path.size() > suffix.size() &&
          path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) {
        prefix = path.substr(0, path.size() - suffix.size());
      }
    } else if (header != reference) {
      BadFile(path, "is a band of another render (its settings differ from " + o.tiles[0] + ")");
    }
    if (tiles.count(k)) BadFile(path, "band " + std::to_string(k) + " given twice");
    tiles[k] = Tile{path, std::move(j)};
  }
  for (int k = 1; k <= n; ++k) {
    if (!tiles.count(k)) {
      BadOption("merge: band " + std::to_string(k) + " of " + std::to_string(n) + " is missing");
    }
  }
  const std::string out_prefix = o.out.empty() ? prefix : o.out;
  if (out_prefix.empty())
    BadOption("merge: cannot tell the prefix from the tile names: give --out");
  CheckOutputFolder(out_prefix);
  Frame f;
  f.width = reference["width"].get<int>();
  f.height = reference["height"].get<int>();
  f.row_begin = 0;
  f.row_end = f.height;
  double seconds = 0.0;
  for (int k = 1; k <= n; ++k) {
    const Tile& t = tiles[k];
    const auto [r0, r1] = BandRows(k, n, f.height);
    if (t.j["row_begin"].get<int>() != r0 || t.j["row_end"].get<int>() != r1 ||
        t.j["pixels"].size() != static_cast<std::size_t>(r1 - r0) * f.width) {
      BadFile(t.path, "its rows are not band " + std::to_string(k) + " of " + std::to_string(n));
    }
    for (const json& p : t.j["pixels"]) f.pixels.push_back(PixelFromJson(p, t.path));
    seconds += t.j["seconds"].get<double>();
  }
  Outputs out;
  out.prefix = out_prefix;
  out.exposure = reference["exposure"].get<double>();
  out.write_points = reference["write_points"].get<bool>();
  out.bounded = reference["bounded"].get<bool>();
  WriteOutputs(f, tiles[1].j["settings"], seconds, out);
  std::printf(
      "nusselt merge: wrote %s.png, .pfm, .irradiance.pfm, .patches.png%s, .json from %d "
      "bands\n",
      out_prefix.c_str(), out.write_points ? ", .points.json" : "", n);
  return 0;
}

}  // namespace nusselt::app
