// nusselt/scene/load.h — reading scenes: one entry point for every format, and the options all
// readers share.
//
//   LoadScene("room.obj", options)             Wavefront OBJ + MTL (obj.h)
//   LoadScene("scene.xml", options)            Mitsuba 0.5/0.6 or 3.x scene XML (mitsuba.h)
//   LoadScene("builtin:living-room", options)  a built-in scene (builtin.h)
//
// Every reader validates each face by the same rules (obj.h) and reports bad input as
// nusselt::Error kBadFile with "FILE:LINE: reason" (faces also "face K"), never a crash or a
// silently wrong scene. Warnings (Scene::warnings) never change the geometry.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "nusselt/scene/scene.h"

namespace nusselt::scene {

// Makes the material called `material` emit `emission` (W m^-2 per channel) from its faces'
// front sides, replacing what the file says (for scenes whose lights carry no emission, such as
// cornell-box-mm's `Ka`-only light). Naming a material the scene does not have is an error.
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

// Reads the scene `source`: "builtin:NAME" (builtin.h), a file ending in .obj (obj.h) or .xml
// (mitsuba.h). Throws nusselt::Error kBadFile for unreadable or malformed input (a folder, a
// missing file, an unknown extension), kBadOption for a bad option value or an unknown built-in
// name (the message lists the known ones).
Scene LoadScene(const std::string& source, const LoadOptions& options = {});

}  // namespace nusselt::scene
