// nusselt/scene/mitsuba.h — the Mitsuba scene XML reader (the 0.5/0.6 format and the 3.x
// spelling): a Scene (scene.h) of the file's shapes, BSDFs, area emitters and perspective
// sensor, validated for the exact pipeline (validate.h). Parsed with pugixml.
//
// ## What is read
//
// Both spellings are accepted whatever `<scene version>` says: `toWorld` / `to_world`,
// `fovAxis` / `fov_axis`, `flipNormals` / `flip_normals`, `diffuseReflectance` /
// `diffuse_reflectance`. `<default name="N" value="V"/>` (3.x) defines `$N` in later attribute
// values.
//
// - Shapes: `obj` (its `filename` relative to the XML's folder, read by the OBJ reader, obj.h:
//   faces keep their OBJ file and line; the OBJ's own materials are replaced by the shape's
//   BSDF), `rectangle` ([-1, 1]^2 in z = 0, front +z) and `cube` ([-1, 1]^3, fronts outward),
//   each placed by its `toWorld` transform. Front sides: a rectangle's or cube's front is
//   Mitsuba's normal (the vertex order is reversed under a mirroring transform so that it stays
//   so); an OBJ face's front is the side from which its transformed vertices are
//   counter-clockwise. `flip_normals` swaps them. Face::where: the OBJ line, or the XML shape
//   element's line.
// - Transforms: `matrix` (16 values row by row, or 9 for the linear part), `translate`
//   (x/y/z attributes or `value`), `scale` (`value` uniform or three values, or x/y/z),
//   `rotate` (axis by x/y/z or `value`, `angle` in degrees, right-handed), `lookat` (`origin`,
//   `target`, `up`; Mitsuba's frame: camera +z towards the target, +y up, +x to the image's
//   left), applied in document order (each one after the previous ones).
// - BSDFs, inline in a shape or top-level with an `id` and `<ref id>`erenced (references may
//   come before the definition): `diffuse` with `reflectance` as `rgb` (three values or one),
//   `srgb` (decimal or #RRGGBB, converted to linear), `spectrum` (one value; a wavelength:value
//   list is approximated by the mean of its values, with a warning), or `float`; default 0.5.
//   `twosided` around one BSDF makes its material two-sided (scene.h). A shape without a BSDF
//   gets Mitsuba's default, diffuse 0.5 ("default_diffuse").
// - Non-diffuse BSDFs (`dielectric`, `conductor`, `roughconductor`, `plastic`, `principled`,
//   ...; also `roughdiffuse`): a warning naming the element and its line, and the FALLBACK: the
//   surface becomes an opaque diffuse occluder whose reflectance is the BSDF's
//   `diffuse_reflectance`, else its `reflectance`, else its `base_color`, else 0.5 grey; a
//   wrapper around another BSDF (`bumpmap`, `normalmap`, `mask`, ...) takes the inner BSDF's
//   result. Glass thus becomes grey (it occludes: nusselt has no transmission), a metal with
//   only specular parameters grey 0.5. A textured reflectance (`texture`, or a `ref` to one) is
//   a warning and 0.5.
// - Area emitters (`<emitter type="area">` inside a shape, `radiance` L as rgb / spectrum):
//   the shape's faces emit E = pi L from their front side (the radiosity of a Lambertian
//   emitter), with the shape's BSDF as reflectance; each such shape gets its own material
//   "emitter_LINE" (LINE: the emitter element's line), so `--emitter` can name it.
//   Other emitters (point, spot, envmap, ...) are not surfaces: a warning, and they are ignored.
// - The `perspective` sensor (`thinlens` as perspective, with a warning) becomes Scene::camera:
//   eye = toWorld(0, 0, 0), look_at = toWorld(0, 0, 1), up = toWorld's image of +y; `fov` in
//   degrees along `fovAxis` (x, the default; y; diagonal; smaller; larger), or `focalLength`
//   ("50mm", the default, on a 36 mm wide film); the film's `width` and `height` (default
//   768 x 576). A mirroring sensor transform is a warning (the image would be mirrored).
// - Ignored without a message: render settings (`integrator`, `sampler`, `film`'s other
//   properties, `rfilter`, and the `mode` element of some exporters), shape and sensor
//   properties that do not change the geometry (`faceNormals`, `maxSmoothAngle`, clip planes,
//   ...). Ignored with a warning: `hide` (a disabled property), `medium`, `phase`, `texture`
//   definitions never used as reflectance.
//
// ## Errors (nusselt::Error kBadFile, "FILE:LINE: reason")
//
// Malformed XML (pugixml's reason at its line), a root that is not `<scene>`, an unknown
// element or one in the wrong place, an unsupported shape (`sphere`, `ply`, `serialized`, ...;
// an unsupported sensor is a warning and no camera), a missing or duplicated `id`, a `ref` to no
// BSDF, a missing attribute, a value that is not a number, a NaN or infinite number anywhere
// (transforms included), a reflectance outside [0, 1] or a negative radiance, a singular transform,
// a sensor whose vertical field of view is not in (0, 180) or whose transform gives no view
// direction, a missing or unreadable OBJ (its own error follows), `include`, an undefined `$name`;
// and a face that breaks the reader rules (validate.h) after its transform.
#pragma once

#include <string>

#include "nusselt/scene/load.h"
#include "nusselt/scene/scene.h"

namespace nusselt::scene {

// Reads a Mitsuba scene XML and the OBJ files it names, then applies options.two_sided and
// options.emitters (ApplyMaterialOptions). Scene::source is `path` as given. Throws
// nusselt::Error kBadFile (see the file comment), or kBadOption for a planarity tolerance that
// is not finite and positive or a bad emitter override.
Scene LoadMitsuba(const std::string& path, const LoadOptions& options = {});

}  // namespace nusselt::scene
