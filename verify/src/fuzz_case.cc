// verify/src/fuzz_case.cc — JSON form of fuzz cases and reproducer files (fuzz_case.h).
#include "fuzz_case.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace nusselt::verify {
namespace {

nlohmann::ordered_json VecJson(const Vec3& v) {
  return nlohmann::ordered_json::array({HexDouble(v.x), HexDouble(v.y), HexDouble(v.z)});
}

Vec3 VecFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error(where + ": expected 3 coordinates");
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_string()) throw std::runtime_error(where + ": coordinates are hex-float strings");
    try {
      v[k] = ParseHexDouble(j[k].get<std::string>());
    } catch (const std::exception& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }
  return v;
}

template <class T>
T Field(const nlohmann::json& j, const char* name, const T& fallback) {
  if (!j.contains(name)) return fallback;
  try {
    return j.at(name).get<T>();
  } catch (const std::exception&) {
    throw std::runtime_error(std::string("field \"") + name + "\" has the wrong type");
  }
}

}  // namespace

std::string HexDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

double ParseHexDouble(const std::string& s) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    throw std::runtime_error("bad number \"" + s + "\"");
  if (!std::isfinite(v)) throw std::runtime_error("non-finite number \"" + s + "\"");
  return v;
}

nlohmann::ordered_json ToJson(const FuzzCase& c) {
  nlohmann::ordered_json j;
  j["class"] = c.cls;
  j["variant"] = c.variant;
  j["seed"] = c.seed;
  j["index"] = c.index;
  j["closed"] = c.closed;
  j["parallel_rectangles"] = c.parallel_rectangles;
  if (c.parallel_rectangles) j["emitter"] = c.emitter;
  j["x"] = VecJson(c.x);
  j["n"] = VecJson(c.n);
  nlohmann::ordered_json faces = nlohmann::ordered_json::array();
  for (const FuzzFace& f : c.faces) {
    nlohmann::ordered_json q;
    nlohmann::ordered_json v = nlohmann::ordered_json::array();
    for (const Vec3& p : f.face.vertices) v.push_back(VecJson(p));
    q["v"] = v;
    q["B"] = VecJson(f.radiosity);
    if (f.enclosure) q["enclosure"] = true;
    faces.push_back(q);
  }
  j["faces"] = faces;
  return j;
}

FuzzCase FuzzCaseFromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("expected a JSON object");
  FuzzCase c;
  c.cls = Field<std::string>(j, "class", "");
  c.variant = Field<std::string>(j, "variant", "");
  c.seed = Field<std::uint64_t>(j, "seed", 0);
  c.index = Field<std::uint64_t>(j, "index", 0);
  c.closed = Field<bool>(j, "closed", false);
  c.parallel_rectangles = Field<bool>(j, "parallel_rectangles", false);
  c.emitter = Field<std::size_t>(j, "emitter", 0);
  if (!j.contains("x") || !j.contains("n") || !j.contains("faces")) {
    throw std::runtime_error("a case needs \"x\", \"n\" and \"faces\"");
  }
  c.x = VecFromJson(j["x"], "x");
  c.n = VecFromJson(j["n"], "n");
  if (c.n == Vec3(0.0)) throw std::runtime_error("\"n\": the normal is zero");
  const nlohmann::json& faces = j["faces"];
  if (!faces.is_array()) throw std::runtime_error("\"faces\" must be an array");
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const std::string where = "faces[" + std::to_string(i) + "]";
    const nlohmann::json& q = faces[i];
    if (!q.is_object() || !q.contains("v") || !q["v"].is_array()) {
      throw std::runtime_error(where + ": expected {\"v\": [...]}");
    }
    FuzzFace f;
    for (std::size_t k = 0; k < q["v"].size(); ++k) {
      f.face.vertices.push_back(VecFromJson(q["v"][k], where + ".v[" + std::to_string(k) + "]"));
    }
    if (q.contains("B")) f.radiosity = VecFromJson(q["B"], where + ".B");
    f.enclosure = Field<bool>(q, "enclosure", false);
    c.faces.push_back(std::move(f));
  }
  if (c.parallel_rectangles && c.emitter >= c.faces.size()) {
    throw std::runtime_error("\"emitter\" is not a face index");
  }
  return c;
}

void WriteReproducer(const std::filesystem::path& path, const Reproducer& r) {
  nlohmann::ordered_json j;
  j["nusselt_reproducer"] = 1;
  j["check"] = r.check;
  j["detail"] = r.detail;
  const nlohmann::ordered_json body = ToJson(r.c);
  for (auto it = body.begin(); it != body.end(); ++it) j[it.key()] = it.value();
  if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path());
  std::ofstream f(path);
  f << j.dump(1) << "\n";
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

Reproducer ReadReproducer(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path.string() + ": cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path.string() + ": not JSON: " + e.what());
  }
  try {
    if (!j.is_object() || !j.contains("nusselt_reproducer")) {
      throw std::runtime_error("not a nusselt reproducer (no \"nusselt_reproducer\" field)");
    }
    Reproducer r;
    r.check = Field<std::string>(j, "check", "");
    r.detail = Field<std::string>(j, "detail", "");
    r.c = FuzzCaseFromJson(j);
    return r;
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

}  // namespace nusselt::verify
