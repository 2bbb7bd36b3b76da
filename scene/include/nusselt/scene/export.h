// nusselt/scene/export.h — writing a Scene as files other renderers read: Wavefront OBJ + MTL,
// and a Mitsuba scene XML (the 0.6 spelling, which Mitsuba 0.6 and this library's reader load)
// with the camera as its perspective sensor.
//
// ## Files (in the folder `dir`, created if missing; NAME = ExportOptions::name)
//
// - NAME.obj: every face, in Scene::faces order, as one `f` line (polygons are kept, never
//   triangulated), vertices shared between faces written once. Coordinates are written as the
//   shortest decimal that reads back as the same double, so LoadScene(NAME.obj) gives exactly
//   the same vertices, faces and face order. `usemtl` before each run of faces of one material.
// - NAME.mtl: one `newmtl` per material, with `Kd` (reflectance) and `Ke` (emission, the
//   radiosity of the front side), again exactly. Faces without a material (-1: black,
//   one-sided) use a material "none" with Kd = Ke = 0. MTL cannot say "two-sided": such
//   materials carry a comment, and the OBJ must be loaded with --two-sided to get them back.
//   Material names are the scene's with white space replaced by '_', made unique by a suffix
//   "_2", "_3", ... where two would collide.
// - NAME.xml: a Mitsuba scene: per material one `obj` shape reading NAME-meshes/MATERIAL.obj
//   (the faces of that material, in scene order), with a `diffuse` BSDF of the reflectance
//   (`twosided` around it for two-sided materials) and, for emitters, an `area` emitter of
//   radiance L = E / pi (mitsuba.h); the camera, when the scene has one, as a `perspective`
//   sensor (`lookat` eye, look_at, up; `fov` with `fovAxis` y; the film's width and height when
//   given). Loading NAME.xml back gives the same faces grouped by material, the same
//   reflectances and sidedness, emissions equal up to the rounding of E / pi * pi, and the
//   camera up to the rounding of the lookat frame.
//
// Files are written whole or not at all: each goes to a temporary name first and is renamed.
#pragma once

#include <string>
#include <vector>

#include "nusselt/scene/scene.h"

namespace nusselt::scene {

struct ExportOptions {
  // Base name of the files (default "scene"); a plain file name (no '/', not "." or "..").
  std::string name = "scene";
  // false (default): an existing file of the same name is an error (nothing is written).
  // true: existing files are replaced.
  bool overwrite = false;
};

// The paths written, in the order written.
struct ExportedFiles {
  std::string obj, mtl, xml;
  std::vector<std::string> meshes;  // NAME-meshes/*.obj, one per material used
};

// Writes `scene` into `dir` (see the file comment). Throws nusselt::Error kBadOption for a bad
// name, kBadFile (naming the path) for a file that exists without options.overwrite, a folder
// that cannot be created or a file that cannot be written, kNonFiniteInput for a non-finite
// vertex, reflectance or emission.
ExportedFiles ExportScene(const Scene& scene, const std::string& dir,
                          const ExportOptions& options = {});

}  // namespace nusselt::scene
