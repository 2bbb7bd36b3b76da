// verify/fuzz/obj_fuzzer.cc — libFuzzer harness for the OBJ/MTL reader (scene/obj.h) and, on
// small scenes it accepts, the exact irradiance query (scene/exact_scene.h).
//
// ## Input
//
// The bytes up to the first NUL are the OBJ file, the bytes after it (if any) the MTL file. Both
// are written to a temporary folder of this process (LoadObj reads files only): the OBJ as
// scene.obj, the MTL under the first name of the first `mtllib` line when that name is a plain
// file name (letters, digits, '.', '_', '-'; not "." or ".."; at most 200 of them), as
// scene.mtl when there is no mtllib line. LoadObj resolves relative mtllib names against the
// OBJ's folder, so the scene finds its MTL; any other name (a path, an escape, one too long for
// a file name) is not written and must be reported missing. When the MTL part is the single byte
// NUL (the input ends in two NULs), a folder of that name is made instead, which must be
// reported as a folder (regressions/obj/mtllib-folder).
//
// ## Checks (a violation aborts)
//
// - LoadObj with the default options and with permissive ones (allow_non_planar,
//   allow_missing_materials) either returns or throws nusselt::Error kBadFile whose message names
//   the OBJ or the MTL file and never says "internal:" (the reader's word for a disagreement of
//   its two passes, a bug, never the user's mistake) unless the input itself does (a message
//   may quote it: regressions/obj/internal-quoted-from-the-input); nothing else is thrown, no
//   sanitizer report;
// - whatever the default options accept, the permissive ones accept with the same faces;
// - an accepted scene has finite vertices, faces of >= 3 vertices that say their file and line,
//   material indices in [-1, materials), reflectances in [0, 1], finite non-negative emissions,
//   for faces accepted by the default options a measured non-planarity within the tolerance
//   (validate.h MeasurePlanarity, for faces that are not exactly planar), no face visiting a
//   point twice;
// - for accepted scenes of at most 64 faces: ExactScene builds from the scene and its
//   DirectRadiosity (the loader has validated every face), and Irradiance at a point off every
//   face plane (tried from a few candidates near the bounding box centre) gives
//   0 <= covered <= 1 + 1e-12 and a finite H.
//
// With OBJ_FUZZER_VERBOSE set in the environment, every error message is printed (to check by
// eye which ones carry a line number: the MTL numbers read by tinyobjloader and its own errors
// have none, obj.h).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <glm/common.hpp>

#include "harness_files.h"
#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/obj.h"
#include "nusselt/scene/validate.h"

extern const char nusselt::fuzz_support::kHarnessName[] = "obj_fuzzer";

namespace {

namespace fs = std::filesystem;
namespace sc = nusselt::scene;
using nusselt::robust::Sign;
using nusselt::robust::Vec3;

using nusselt::fuzz_support::Expect;
using nusselt::fuzz_support::Fail;
using nusselt::fuzz_support::Folder;
using nusselt::fuzz_support::Write;

// The first name of the first `mtllib` statement, if it is a plain file name.
std::string MtlName(std::string_view obj) {
  std::size_t at = 0;
  while (at < obj.size()) {
    std::size_t end = obj.find('\n', at);
    if (end == std::string_view::npos) end = obj.size();
    std::string_view line = obj.substr(at, end - at);
    at = end + 1;
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.substr(0, 7) != "mtllib " && line.substr(0, 7) != "mtllib\t") continue;
    line.remove_prefix(7);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    std::string name;
    for (char c : line) {
      if (c == ' ' || c == '\t' || c == '\r') break;
      const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                         (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
      if (!plain) return "";
      name += c;
    }
    // A name longer than a file name may be (NAME_MAX, 255 on Linux) cannot be written either.
    if (name.empty() || name == "." || name == ".." || name == "scene.obj" || name.size() > 200) {
      return "";
    }
    return name;
  }
  return "scene.mtl";
}

// Whether the input contains "internal:" (then a message may quote it).
bool g_input_says_internal = false;

// Loads with the given options; nullopt-like false when the loader refused the file.
bool Load(const std::string& path, const sc::LoadOptions& options, sc::Scene* scene) {
  try {
    *scene = sc::LoadObj(path, options);
    return true;
  } catch (const nusselt::Error& e) {
    const std::string msg = e.what();
    if (std::getenv("OBJ_FUZZER_VERBOSE")) std::fprintf(stderr, "obj_fuzzer: %s\n", msg.c_str());
    Expect(e.code() == nusselt::ErrorCode::kBadFile, "error code is not kBadFile: " + msg);
    Expect(msg.find(Folder().string()) != std::string::npos, "error message names no file: " + msg);
    Expect(g_input_says_internal || msg.find("internal:") == std::string::npos,
           "an internal error on user input: " + msg);
    return false;
  }
}

void CheckScene(const sc::Scene& s, const std::string& path, const sc::LoadOptions& options,
                bool strict) {
  for (const sc::Material& m : s.materials) {
    Expect(nusselt::robust::IsFinite(m.reflectance) && nusselt::robust::IsFinite(m.emission),
           "non-finite Kd or Ke accepted");
    Expect(m.reflectance.x >= 0 && m.reflectance.y >= 0 && m.reflectance.z >= 0,
           "negative Kd accepted");
    Expect(m.reflectance.x <= 1 && m.reflectance.y <= 1 && m.reflectance.z <= 1,
           "Kd above 1 accepted");
    Expect(m.emission.x >= 0 && m.emission.y >= 0 && m.emission.z >= 0, "negative Ke accepted");
    Expect(!m.where.file.empty() && m.where.line >= 1, "material " + m.name + ": no newmtl line");
  }
  for (std::size_t k = 0; k < s.faces.size(); ++k) {
    const sc::Face& f = s.faces[k];
    const std::string name = "face " + std::to_string(k) + ": ";
    Expect(f.vertices.size() >= 3, name + "fewer than 3 vertices");
    for (const Vec3& v : f.vertices)
      Expect(nusselt::robust::IsFinite(v), name + "non-finite vertex accepted");
    Expect(f.material >= -1 && f.material < static_cast<int>(s.materials.size()),
           name + "material index out of range");
    Expect(f.where.file == path && f.where.line >= 1, name + "no file and line");
    if (strict && !nusselt::hemisphere::AnalyzeFace(f.vertices).planar) {
      const double non_planarity = sc::MeasurePlanarity(f.vertices).relative();
      Expect(non_planarity <= options.planarity_tolerance * (1 + 1e-12),
             name + "non-planar face accepted");
    }
    // A face that visits a point twice is not a simple polygon and must be refused (obj.h;
    // regressions/obj/repeated-vertices-accepted).
    for (std::size_t i = 0; i < f.vertices.size(); ++i) {
      for (std::size_t j = i + 1; j < f.vertices.size(); ++j) {
        Expect(f.vertices[i] != f.vertices[j], name + "a repeated vertex was accepted");
      }
    }
  }
}

// A point off every face plane: the bounding box centre moved by odd fractions of its size.
Vec3 QueryPoint(const sc::Scene& s) {
  Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (const sc::Face& f : s.faces) {
    for (const Vec3& v : f.vertices) {
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
  }
  const Vec3 mid = lo * 0.5 + hi * 0.5, half = hi * 0.5 - lo * 0.5;
  const Vec3 offsets[] = {Vec3(0.1234, 0.2345, 0.3456), Vec3(-0.31, 0.17, -0.23),
                          Vec3(0.0713, -0.4419, 0.1931), Vec3(1.37, 1.59, -1.71)};
  Vec3 x = mid;
  for (const Vec3& o : offsets) {
    x = mid + o * glm::max(half, Vec3(1e-3 * (half.x + half.y + half.z)));
    if (!nusselt::robust::IsFinite(x)) continue;
    bool off = true;
    for (const sc::Face& f : s.faces) {
      // x lies in the face's plane iff it is coplanar with every three consecutive vertices
      // (a planar face; for a non-planar one this is a sufficient test for "off").
      bool in_plane = true;
      for (std::size_t i = 0; i + 2 < f.vertices.size() && in_plane; ++i) {
        in_plane = nusselt::robust::Orient(f.vertices[i], f.vertices[i + 1], f.vertices[i + 2],
                                           x) == Sign::Zero;
      }
      off = off && !in_plane;
    }
    if (off) return x;
  }
  return x;
}

void CheckIrradiance(const sc::Scene& s) {
  if (s.faces.empty() || s.faces.size() > 64) return;
  const Vec3 x = QueryPoint(s);
  if (!nusselt::robust::IsFinite(x)) return;
  try {
    const sc::ExactScene scene(s, sc::DirectRadiosity(s));
    for (const Vec3& n : {Vec3(0.0, 0.0, 1.0), Vec3(0.3, -1.0, 0.2)}) {
      const sc::PointIrradiance r = sc::Irradiance(scene, x, n);
      Expect(r.covered >= -1e-12 && r.covered <= 1.0 + 1e-12,
             "covered out of [0, 1]: " + std::to_string(r.covered));
      Expect(nusselt::robust::IsFinite(r.H), "H not finite");
    }
  } catch (const nusselt::Error& e) {
    // Every face was validated by the loader, so nothing may be refused here, whatever the range
    // of its coordinates (pinned by regressions/obj/irradiance-zero-direction).
    Fail(std::string("ExactScene / Irradiance refused a loaded scene: ") + e.what());
  }
}

bool SameGeometry(const sc::Scene& a, const sc::Scene& b) {
  if (a.faces.size() != b.faces.size()) return false;
  for (std::size_t k = 0; k < a.faces.size(); ++k) {
    if (a.faces[k].vertices != b.faces[k].vertices) return false;
    if (a.faces[k].material != b.faces[k].material) return false;
    if (a.faces[k].where.line != b.faces[k].where.line) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = bytes.find('\0');
  const std::string_view obj = bytes.substr(0, nul);
  const bool has_mtl = nul != std::string_view::npos;
  g_input_says_internal = bytes.find("internal:") != std::string_view::npos;
  const fs::path& dir = Folder();
  const std::string path = (dir / "scene.obj").string();
  Write(path, obj);
  const std::string mtl_name = MtlName(obj);
  fs::path mtl;
  if (has_mtl && !mtl_name.empty()) {
    mtl = dir / mtl_name;
    const std::string_view mtl_bytes = bytes.substr(nul + 1);
    if (mtl_bytes == std::string_view("\0", 1)) {
      std::error_code ec;
      if (!fs::create_directory(mtl, ec) && ec) Fail("cannot create " + mtl.string());
    } else {
      Write(mtl, mtl_bytes);
    }
  }

  try {
    const sc::LoadOptions strict;
    sc::LoadOptions loose;
    loose.allow_non_planar = true;
    loose.allow_missing_materials = true;
    sc::Scene a, b;
    const bool ok_strict = Load(path, strict, &a);
    const bool ok_loose = Load(path, loose, &b);
    if (ok_strict) {
      Expect(ok_loose, "accepted by the default options, refused by the permissive ones");
      Expect(SameGeometry(a, b), "default and permissive options read different faces");
      CheckScene(a, path, strict, true);
    }
    if (ok_loose) {
      CheckScene(b, path, loose, false);
      CheckIrradiance(b);
    }
    if (ok_strict) CheckIrradiance(a);
  } catch (const std::exception& e) {
    Fail(std::string("unexpected exception: ") + e.what());
  }

  std::error_code ec;
  if (!mtl.empty()) fs::remove_all(mtl, ec);
  return 0;
}
