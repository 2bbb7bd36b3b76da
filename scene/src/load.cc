// scene/src/load.cc — LoadScene: the dispatch on the source's form, and the material options
// every format shares (load.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "nusselt/robust/error.h"
#include "nusselt/scene/load.h"
#include "readers.h"

namespace nusselt::scene {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kBuiltinPrefix = "builtin:";
constexpr const char* kKnownFormats = "expected .obj, .xml or builtin:NAME";

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The reader for a file, by its extension.
Scene ReadFile(const std::string& path, const LoadOptions& options) {
  const std::string ext = Lower(fs::path(path).extension().string());
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw Error(ErrorCode::kBadFile,
                path + (ext == ".obj"   ? ": is a folder, not an OBJ file"
                        : ext == ".xml" ? ": is a folder, not a Mitsuba XML file"
                                        : ": is a folder, not a scene file (" +
                                              std::string(kKnownFormats) + ")"));
  }
  if (ext == ".obj") return internal::ReadObj(path, options);
  if (ext == ".xml") return internal::ReadMitsuba(path, options);
  if (ext.empty()) {
    throw Error(ErrorCode::kBadFile, path +
                                         ": the file name has no extension, so its format is "
                                         "unknown (" +
                                         std::string(kKnownFormats) + ")");
  }
  throw Error(ErrorCode::kBadFile,
              path + ": unknown scene format '" + ext + "' (" + std::string(kKnownFormats) + ")");
}

bool FiniteNonNegative(const Vec3& v) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(v[k]) || v[k] < 0.0) return false;
  }
  return true;
}

std::string MaterialNames(const Scene& scene) {
  if (scene.materials.empty()) return "it has no materials";
  std::string names;
  for (const Material& m : scene.materials) {
    const std::string quoted = "'" + m.name + "'";
    if (names.find(quoted) != std::string::npos) continue;  // duplicate names listed once
    names += (names.empty() ? "its materials: " : ", ") + quoted;
  }
  return names;
}

}  // namespace

namespace internal {

void CheckLoadOptions(const LoadOptions& options) {
  if (!(options.planarity_tolerance > 0.0) || !std::isfinite(options.planarity_tolerance)) {
    throw Error(ErrorCode::kBadOption, "planarity tolerance must be finite and positive");
  }
}

void WarnIfNoFaces(Scene& scene) {
  if (scene.faces.empty()) scene.warnings.push_back(scene.source + ": no faces");
}

}  // namespace internal

void RequireFaces(const Scene& scene, std::string_view command) {
  if (!scene.faces.empty()) return;
  throw Error(ErrorCode::kBadFile,
              scene.source + ": no faces (" + std::string(command) + " needs at least one)");
}

void ApplyMaterialOptions(Scene& scene, const LoadOptions& options) {
  // Check every override before changing anything.
  for (const EmitterOverride& e : options.emitters) {
    const bool known = std::any_of(scene.materials.begin(), scene.materials.end(),
                                   [&](const Material& m) { return m.name == e.material; });
    if (!known) {
      throw Error(ErrorCode::kBadOption, "emitter '" + e.material + "': " + scene.source +
                                             " has no material of that name (" +
                                             MaterialNames(scene) + ")");
    }
    if (!FiniteNonNegative(e.emission)) {
      throw Error(ErrorCode::kBadOption,
                  "emitter '" + e.material + "': the emission must be finite and non-negative");
    }
  }
  if (options.two_sided) {
    for (Material& m : scene.materials) m.two_sided = true;
  }
  for (const EmitterOverride& e : options.emitters) {
    for (Material& m : scene.materials) {
      if (m.name == e.material) m.emission = e.emission;
    }
  }
}

Scene LoadScene(const std::string& source, const LoadOptions& options) {
  internal::CheckLoadOptions(options);
  Scene scene = source.rfind(kBuiltinPrefix, 0) == 0
                    ? internal::ReadBuiltin(source.substr(kBuiltinPrefix.size()), options)
                    : ReadFile(source, options);
  scene.source = source;
  internal::WarnIfNoFaces(scene);
  ApplyMaterialOptions(scene, options);
  return scene;
}

}  // namespace nusselt::scene
