// verify/src/fuzz_case.h — one case of the `nusselt-verify fuzz` campaign: a small scene of
// planar polygons seen from one point, as generated, checked, minimised and replayed.
//
// A case is plain data (scene points as doubles), so that every check — ours and the references
// — starts from the same exact input, and a reproducer file holds the whole case in hex floats:
// replaying it needs no generator, and a minimised case (faces or vertices removed) is still a
// case. Generators (fuzz_generate.cc) are deterministic in (class, seed, index).
//
// Reproducer files are JSON:
//   {"nusselt_reproducer": 1, "class": "touching", "variant": "roof", "seed": 7, "index": 1234,
//    "check": "visibility", "detail": "...", "closed": false, "parallel_rectangles": false,
//    "x": ["0x1p+0", ...], "n": [...],
//    "faces": [{"v": [["0x1p-1", "0x0p+0", "0x1p+0"], ...], "B": [...], "enclosure": false}, ...]}
// Every coordinate is a C99 hex float string (exact); "check" and "detail" say what disagreed
// when the file was written (replay re-runs every check regardless).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "nusselt/robust/predicates.h"
#include "nusselt/scene/scene.h"

namespace nusselt::verify {

using robust::Vec3;

// A scene face (scene::Face: only its vertices are used; no material) and what the campaign
// needs besides.
struct FuzzFace {
  FuzzFace() = default;
  FuzzFace(std::vector<Vec3> vertices, Vec3 b, bool in_enclosure)
      : face{std::move(vertices)}, radiosity(b), enclosure(in_enclosure) {}

  scene::Face face;        // planar (up to the class's perturbations), counter-clockwise seen
                           // from the front
  Vec3 radiosity{0.0};     // B of the front side (RGB; the back sends 0); 0: occluder only
  bool enclosure = false;  // part of the watertight room of a closed case (never removed by the
                           // minimiser: the closed-scene invariant needs it)
};

struct FuzzCase {
  std::string cls;      // class name (fuzz_campaign.h)
  std::string variant;  // which generator of the class made it
  std::uint64_t seed = 0, index = 0;
  Vec3 x{0.0}, n{0.0, 0.0, 1.0};  // viewpoint and its normal (n need not be unit length)
  std::vector<FuzzFace> faces;
  // The enclosure faces form a watertight room with x strictly inside: the visible form factors
  // sum to 1.
  bool closed = false;
  // The preconditions of ReferenceParallelRectangles (fuzz_reference.h) hold by construction:
  // n is a coordinate axis, every face an axis-aligned rectangle perpendicular to it, and the
  // only emitter is faces[emitter].
  bool parallel_rectangles = false;
  std::size_t emitter = 0;
};

// Exact JSON form (hex float strings) and back. FromJson throws std::runtime_error naming the
// field on a malformed document.
nlohmann::ordered_json ToJson(const FuzzCase& c);
FuzzCase FuzzCaseFromJson(const nlohmann::json& j);

// "%a" text of a double, and its inverse (throws std::runtime_error on a bad or non-finite
// string).
std::string HexDouble(double v);
double ParseHexDouble(const std::string& s);

// A reproducer: the case and what disagreed.
struct Reproducer {
  FuzzCase c;
  std::string check;   // name of the first check that disagreed
  std::string detail;  // its message
};
void WriteReproducer(const std::filesystem::path& path, const Reproducer& r);
// Throws std::runtime_error naming the file (and the JSON position or field) on bad input.
Reproducer ReadReproducer(const std::filesystem::path& path);

}  // namespace nusselt::verify
