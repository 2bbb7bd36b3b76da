// verify/fuzz/xml_fuzzer.cc — libFuzzer harness for the Mitsuba XML reader (scene/mitsuba.h)
// and, on small scenes it accepts, the exact irradiance query (scene/exact_scene.h). The sibling
// of obj_fuzzer.cc.
//
// ## Input
//
// The bytes up to the first NUL are the XML file, written as scene.xml to a temporary folder of
// this process; the bytes after it (if any) are written as mesh.obj beside it, so that
// `<shape type="obj"><string name="filename" value="mesh.obj"/>` finds a mesh. Without a NUL no
// mesh.obj exists and every obj shape must be reported missing.
//
// ## Checks (a violation aborts)
//
// - LoadMitsuba with the default options and with permissive ones (allow_non_planar,
//   allow_missing_materials, two_sided) either returns or throws nusselt::Error kBadFile whose
//   message names a file of the folder and does not contain "internal:" (a message of that form
//   means a broken invariant, never bad input) unless the input itself contains it (messages
//   quote element names and values: regressions/xml/internal-quoted-from-the-input); nothing
//   else is thrown, no sanitizer report;
// - whatever the default options accept, the permissive ones accept with the same faces;
// - an accepted scene has finite vertices, faces of >= 3 vertices that say their file and line,
//   material indices in [-1, materials), reflectances in [0, 1], finite non-negative emissions;
//   a camera, if any, with a finite eye, look_at and up, a view direction not parallel to up, a
//   vertical field of view in (0, 180) and a positive image size;
// - for accepted scenes of at most 64 faces: ExactScene builds from the scene and its
//   DirectRadiosity, and Irradiance at a point off every face plane gives
//   0 <= covered <= 1 + 1e-12 and a finite H.
//
// With XML_FUZZER_VERBOSE set in the environment, every error message is printed.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <glm/common.hpp>

#include "harness_files.h"
#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/mitsuba.h"

extern const char nusselt::fuzz_support::kHarnessName[] = "xml_fuzzer";

namespace {

namespace fs = std::filesystem;
namespace sc = nusselt::scene;
using nusselt::robust::Sign;
using nusselt::robust::Vec3;

using nusselt::fuzz_support::Expect;
using nusselt::fuzz_support::Fail;
using nusselt::fuzz_support::Folder;
using nusselt::fuzz_support::Write;

// Whether the input contains "internal:" (then a message may quote it).
bool g_input_says_internal = false;

bool Load(const std::string& path, const sc::LoadOptions& options, sc::Scene* scene) {
  try {
    *scene = sc::LoadMitsuba(path, options);
    return true;
  } catch (const nusselt::Error& e) {
    const std::string msg = e.what();
    if (std::getenv("XML_FUZZER_VERBOSE")) std::fprintf(stderr, "xml_fuzzer: %s\n", msg.c_str());
    Expect(e.code() == nusselt::ErrorCode::kBadFile, "error code is not kBadFile: " + msg);
    Expect(msg.find(Folder().string()) != std::string::npos, "error message names no file: " + msg);
    Expect(g_input_says_internal || msg.find("internal:") == std::string::npos,
           "an internal error on user input: " + msg);
    return false;
  }
}

void CheckScene(const sc::Scene& s) {
  for (const sc::Material& m : s.materials) {
    Expect(nusselt::robust::IsFinite(m.reflectance) && nusselt::robust::IsFinite(m.emission),
           "non-finite reflectance or emission");
    for (int c = 0; c < 3; ++c) {
      Expect(m.reflectance[c] >= 0 && m.reflectance[c] <= 1, "reflectance outside [0, 1]");
      Expect(m.emission[c] >= 0, "negative emission");
    }
  }
  for (std::size_t k = 0; k < s.faces.size(); ++k) {
    const sc::Face& f = s.faces[k];
    const std::string name = "face " + std::to_string(k) + ": ";
    Expect(f.vertices.size() >= 3, name + "fewer than 3 vertices");
    for (const Vec3& v : f.vertices)
      Expect(nusselt::robust::IsFinite(v), name + "non-finite vertex accepted");
    Expect(f.material >= -1 && f.material < static_cast<int>(s.materials.size()),
           name + "material index out of range");
    Expect(!f.where.file.empty() && f.where.line >= 1, name + "no file and line");
  }
  for (const std::string& w : s.warnings) {
    Expect(g_input_says_internal || w.find("internal:") == std::string::npos,
           "an internal warning: " + w);
  }
  if (s.camera) {
    const sc::Camera& c = *s.camera;
    Expect(nusselt::robust::IsFinite(c.eye) && nusselt::robust::IsFinite(c.look_at) &&
               nusselt::robust::IsFinite(c.up),
           "non-finite camera");
    const Vec3 d = c.look_at - c.eye;
    const Vec3 x(d.y * c.up.z - d.z * c.up.y, d.z * c.up.x - d.x * c.up.z,
                 d.x * c.up.y - d.y * c.up.x);
    Expect(x != Vec3(0.0), "camera view direction parallel to up (or zero)");
    Expect(c.vertical_fov_degrees > 0 && c.vertical_fov_degrees < 180, "fov out of (0, 180)");
    Expect(c.width > 0 && c.height > 0, "camera image size not positive");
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
    // Every face was validated by the reader, so nothing may be refused here.
    Fail(std::string("ExactScene / Irradiance refused a loaded scene: ") + e.what());
  }
}

bool SameGeometry(const sc::Scene& a, const sc::Scene& b) {
  if (a.faces.size() != b.faces.size()) return false;
  for (std::size_t k = 0; k < a.faces.size(); ++k) {
    if (a.faces[k].vertices != b.faces[k].vertices) return false;
    if (a.faces[k].material != b.faces[k].material) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = bytes.find('\0');
  g_input_says_internal = bytes.find("internal:") != std::string_view::npos;
  const fs::path& dir = Folder();
  const std::string path = (dir / "scene.xml").string();
  Write(path, bytes.substr(0, nul));
  const fs::path mesh = dir / "mesh.obj";
  std::error_code ec;
  fs::remove(mesh, ec);
  if (nul != std::string_view::npos) Write(mesh, bytes.substr(nul + 1));

  try {
    const sc::LoadOptions strict;
    sc::LoadOptions loose;
    loose.allow_non_planar = true;
    loose.allow_missing_materials = true;
    loose.two_sided = true;
    sc::Scene a, b;
    const bool ok_strict = Load(path, strict, &a);
    const bool ok_loose = Load(path, loose, &b);
    if (ok_strict) {
      Expect(ok_loose, "accepted by the default options, refused by the permissive ones");
      Expect(SameGeometry(a, b), "default and permissive options read different faces");
      CheckScene(a);
      CheckIrradiance(a);
    }
    if (ok_loose) CheckScene(b);
  } catch (const std::exception& e) {
    Fail(std::string("unexpected exception: ") + e.what());
  }
  return 0;
}
