// octree/src/solution.cc — SOLUTION.json (solution.h).
#include "nusselt/octree/solution.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "nusselt/robust/error.h"

namespace nusselt::octree {
namespace {

using nlohmann::json;

class Fnv {
 public:
  void Bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ c[i]) * 0x100000001b3ull;
  }
  void Double(double d) {
    if (d == 0) d = 0;  // -0 and +0 alike
    Bytes(&d, sizeof d);
  }
  void Vec(const Vec3& v) {
    Double(v.x);
    Double(v.y);
    Double(v.z);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

std::string Hex(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

[[noreturn]] void Bad(const std::string& path, const std::string& why) {
  throw Error(ErrorCode::kBadFile, path + ": " + why);
}

double Number(const json& j, const std::string& path, const std::string& what) {
  if (!j.is_number()) Bad(path, what + " is not a number");
  const double d = j.get<double>();
  if (!std::isfinite(d)) Bad(path, what + " is not finite");
  return d;
}

}  // namespace

std::uint64_t SceneFingerprint(const scene::Scene& scene) {
  Fnv h;
  const std::uint64_t nf = scene.faces.size(), nm = scene.materials.size();
  h.Bytes(&nf, sizeof nf);
  for (const scene::Face& f : scene.faces) {
    const std::uint64_t nv = f.vertices.size();
    h.Bytes(&nv, sizeof nv);
    for (const Vec3& v : f.vertices) h.Vec(v);
    const std::int64_t m = f.material;
    h.Bytes(&m, sizeof m);
  }
  h.Bytes(&nm, sizeof nm);
  for (const scene::Material& m : scene.materials) {
    h.Vec(m.reflectance);
    h.Vec(m.emission);
    const unsigned char t = m.two_sided ? 1 : 0;
    h.Bytes(&t, 1);
  }
  return h.value();
}

Solution MakeSolution(const scene::Scene& scene, const Octree& built,
                      const RadiositySolution& solved) {
  Solution s;
  s.scene_source = scene.source;
  s.scene_faces = scene.faces.size();
  s.fingerprint = SceneFingerprint(scene);
  s.params = built.params();
  s.iterations = solved.iterations;
  s.residual = solved.residual;
  s.max_row_sum_error = solved.max_row_sum_error;
  s.radiosity = solved.radiosity;
  return s;
}

void WriteSolution(const std::string& path, const Solution& s) {
  json j;
  j["format"] = "nusselt-solution";
  j["version"] = 1;
  j["scene"] = {
      {"source", s.scene_source}, {"faces", s.scene_faces}, {"fingerprint", Hex(s.fingerprint)}};
  j["params"] = {{"max_patch_size", s.params.max_patch_size},
                 {"energy_threshold", s.params.energy_threshold},
                 {"max_level", s.params.max_level}};
  j["patches"] = s.radiosity.size();
  j["iterations"] = s.iterations;
  j["residual"] = s.residual;
  j["max_row_sum_error"] = s.max_row_sum_error;
  json rad = json::array();
  for (const SideRadiosity& r : s.radiosity) {
    rad.push_back({r.front.x, r.front.y, r.front.z, r.back.x, r.back.y, r.back.z});
  }
  j["radiosity"] = std::move(rad);
  std::ofstream out(path);
  // nlohmann writes doubles in the shortest form that reads back exactly.
  out << j.dump() << "\n";
  if (!out) throw Error(ErrorCode::kBadFile, path + ": cannot write");
}

Solution ReadSolution(const std::string& path) {
  std::ifstream in(path);
  if (!in) Bad(path, "cannot open");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    Bad(path, std::string("not JSON (") + e.what() + ")");
  }
  if (!j.is_object() || j.value("format", "") != "nusselt-solution") {
    Bad(path, "not a nusselt solution (\"format\": \"nusselt-solution\" missing)");
  }
  if (!j.contains("version") || j["version"] != 1) Bad(path, "unsupported version");
  Solution s;
  try {
    const json& sc = j.at("scene");
    s.scene_source = sc.at("source").get<std::string>();
    s.scene_faces = sc.at("faces").get<std::size_t>();
    const std::string fp = sc.at("fingerprint").get<std::string>();
    char* end = nullptr;
    s.fingerprint = std::strtoull(fp.c_str(), &end, 16);
    if (fp.size() != 16 || *end != '\0') Bad(path, "scene.fingerprint is not 16 hex digits");
    const json& p = j.at("params");
    s.params.max_patch_size = Number(p.at("max_patch_size"), path, "params.max_patch_size");
    s.params.energy_threshold = Number(p.at("energy_threshold"), path, "params.energy_threshold");
    s.params.max_level = p.at("max_level").get<int>();
    s.iterations = j.at("iterations").get<int>();
    s.residual = Number(j.at("residual"), path, "residual");
    s.max_row_sum_error = Number(j.at("max_row_sum_error"), path, "max_row_sum_error");
    const json& rad = j.at("radiosity");
    if (!rad.is_array()) Bad(path, "radiosity is not an array");
    const std::size_t n = j.at("patches").get<std::size_t>();
    if (rad.size() != n) {
      Bad(path, "radiosity has " + std::to_string(rad.size()) + " entries for " +
                    std::to_string(n) + " patches");
    }
    for (std::size_t i = 0; i < rad.size(); ++i) {
      const json& r = rad[i];
      const std::string what = "radiosity[" + std::to_string(i) + "]";
      if (!r.is_array() || r.size() != 6) Bad(path, what + " is not 6 numbers");
      SideRadiosity b;
      for (int c = 0; c < 3; ++c) {
        b.front[c] = Number(r[static_cast<std::size_t>(c)], path, what);
        b.back[c] = Number(r[static_cast<std::size_t>(c + 3)], path, what);
      }
      s.radiosity.push_back(b);
    }
  } catch (const json::exception& e) {
    Bad(path, std::string("malformed (") + e.what() + ")");
  }
  ValidateParams(s.params);
  return s;
}

void CheckSolution(const Solution& s, const scene::Scene& scene, const Octree& built,
                   const std::string& path) {
  const std::uint64_t fp = SceneFingerprint(scene);
  if (fp != s.fingerprint || s.scene_faces != scene.faces.size()) {
    Bad(path, "made for another scene (" + s.scene_source + ", " + std::to_string(s.scene_faces) +
                  " faces, fingerprint " + Hex(s.fingerprint) + "; this scene: " +
                  std::to_string(scene.faces.size()) + " faces, fingerprint " + Hex(fp) + ")");
  }
  if (s.radiosity.size() != built.patches().size()) {
    Bad(path, "has " + std::to_string(s.radiosity.size()) +
                  " radiosities but the octree of its "
                  "parameters has " +
                  std::to_string(built.patches().size()) + " patches");
  }
}

}  // namespace nusselt::octree
