// localpass/app/irradiance_command.cc
#include "irradiance_command.h"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "files.h"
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
    for (const auto& [key, value] : q.items()) {
      if (key != "p" && key != "n") Bad(path, where + "unknown key \"" + key + "\"");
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

}  // namespace

int RunIrradiance(const IrradianceCommandOptions& options) {
  // A points file that cannot be read is reported before the scene is loaded (which can take long).
  CheckReadableFile(options.points, "a points file (JSON)");
  const scene::Scene scene = LoadSceneFromArguments(options.scene_args);
  const std::vector<Query> points = ReadPoints(options.points);

  // --direct: B = E on the front, 0 on the back. The global pass does not exist yet, so this is
  // the only mode.
  const scene::ExactScene exact(scene, scene::DirectRadiosity(scene));
  scene::IrradianceOptions io;
  io.cull_backfaces = options.cull_backfaces;
  io.want_fragments = options.fragments;

  const bool progress = points.size() >= 20 && isatty(fileno(stderr));
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    scene::PointIrradiance r;
    try {
      r = scene::Irradiance(exact, points[i].p, points[i].n, io);
    } catch (const Error& e) {
      throw Error(e.code(), options.points + ": point " + std::to_string(i) + ": " + e.what());
    }
    nlohmann::ordered_json o;
    o["H"] = {r.H.x, r.H.y, r.H.z};
    o["covered"] = r.covered;
    o["patches_projected"] = r.patches_projected;
    o["fully_covered"] = r.fully_covered;
    if (options.fragments) {
      nlohmann::ordered_json f = nlohmann::ordered_json::array();
      for (const scene::FaceFragment& g : r.fragments) {
        f.push_back({{"face", g.face},
                     {"front", g.front},
                     {"solid_angle", g.solid_angle},
                     {"form_factor", g.form_factor}});
      }
      o["fragments"] = std::move(f);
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
  nlohmann::ordered_json out;
  out["points"] = std::move(results);
  std::cout << out.dump() << "\n";
  std::cout.flush();
  if (!std::cout) throw Error(ErrorCode::kBadFile, "stdout: write error");
  return 0;
}

}  // namespace nusselt::app
