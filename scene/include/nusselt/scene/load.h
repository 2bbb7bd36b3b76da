// nusselt/scene/load.h — reading scenes: one entry point for every format, and the options all
// readers share.
//
//   LoadScene("room.obj", options)             Wavefront OBJ + MTL (obj.h)
//   LoadScene("scene.xml", options)            Mitsuba 0.5/0.6 or 3.x scene XML (mitsuba.h)
//   LoadScene("builtin:living-room", options)  a built-in scene (builtin.h)
//
// Every reader validates each face by the same rules (validate.h) and reports bad input as
// nusselt::Error kBadFile with "FILE:LINE: reason" (faces also "face K"), never a crash or a
// silently wrong scene. Warnings (Scene::warnings) never change the geometry. After reading,
// every entry point applies the material options (ApplyMaterialOptions), whatever the format.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "nusselt/scene/scene.h"

namespace nusselt::scene {

// Makes the material called `material` emit `emission` (W m^-2 per channel, finite, >= 0) from
// its faces' front sides, replacing what the file says (for scenes whose lights carry no
// emission, such as cornell-box-mm's `Ka`-only light). Every material of that name is changed.
// Naming a material the scene does not have is an error.
struct EmitterOverride {
  std::string material;
  Vec3 emission{0.0};
};

struct LoadOptions {
  // Largest distance of a face's vertices from its plane, relative to the face's diameter, that
  // is accepted as planar (default 1e-6). Faces within it that are not EXACTLY planar are split
  // into exactly planar triangles by the exact pipeline (hemisphere/face_decomposition.h).
  double planarity_tolerance = 1e-6;
  // false (default): a face beyond the tolerance is an error. true: a warning, and the face is
  // split into triangles like the faces within the tolerance.
  bool allow_non_planar = false;
  // false (default): a missing MTL file or an undefined material is an error. true: a warning,
  // and the faces concerned get material -1 (black, one-sided).
  bool allow_missing_materials = false;
  // false (default): sidedness as the file says (OBJ: one-sided; Mitsuba: `twosided`). true:
  // every material is two-sided (scene.h), e.g. for rooms modelled with outward-facing walls.
  bool two_sided = false;
  // Applied after reading, in order (see EmitterOverride).
  std::vector<EmitterOverride> emitters;
};

// Reads the scene `source`: "builtin:NAME" (builtin.h), or a file whose extension (any case) is
// .obj (obj.h) or .xml (mitsuba.h); then ApplyMaterialOptions. Scene::source is `source` as
// given. Throws nusselt::Error
// - kBadFile for unreadable or malformed input: the reader's errors, a folder, a file without
//   an extension or with an unknown one (the message names the path and the formats known);
// - kBadOption for a planarity tolerance that is not finite and positive, an unknown built-in
//   name (the message lists the known ones), or a bad emitter override (ApplyMaterialOptions).
// A scene without faces (an empty file, an OBJ with vertices only) is not an error for the
// readers: it gets the warning "SOURCE: no faces" (Scene::warnings), and every irradiance in it
// is 0. A command that needs faces calls RequireFaces.
Scene LoadScene(const std::string& source, const LoadOptions& options = {});

// For the commands that need at least one face (radiosity, render): throws nusselt::Error
// kBadFile "SOURCE: no faces (COMMAND needs at least one)" when `scene` has none; `command`
// names the caller ("nusselt radiosity"). Returns otherwise.
void RequireFaces(const Scene& scene, std::string_view command);

// Applies options.two_sided (every material becomes two-sided; faces without a material stay
// black and one-sided) and then options.emitters, in order. Throws nusselt::Error kBadOption for
// an override naming no material of the scene (the message lists the scene's material names)
// or with a non-finite or negative emission; `scene` is then unchanged.
void ApplyMaterialOptions(Scene& scene, const LoadOptions& options);

}  // namespace nusselt::scene
