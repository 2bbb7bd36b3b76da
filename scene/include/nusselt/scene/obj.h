// nusselt/scene/obj.h — the Wavefront OBJ + MTL reader: a Scene (scene.h) of the file's faces
// with their materials, validated for the exact pipeline.
//
// ## What is read
//
// - Faces (`f`) of any vertex count, kept as the polygons of the file (never triangulated),
//   numbered 0, 1, ... in file order over all objects and groups (the face index is the id every
//   later stage reports); Face::where is the OBJ file and the `f` line. Vertex references `v`,
//   `v/vt`, `v//vn`, `v/vt/vn`, positive (1-based) or negative (relative); normals and texture
//   coordinates are not used. Front side: the side from which the vertices are counter-clockwise
//   (OBJ convention).
// - Materials (`mtllib`, `usemtl`): MTL `Kd` is Material::reflectance, `Ke` Material::emission
//   (the radiosity an emitter's front side sends, in the scene's units); Material::where is the
//   MTL file and the `newmtl` line. Every material is one-sided (LoadOptions::two_sided makes them
//   two-sided). Faces before any `usemtl` get material -1 (black); a material without `Kd` / `Ke`
//   has 0 for it. `Ka` is NOT emission: a scene without `Ke` (e.g. cornell-box-mm, whose light has
//   only `Ka 20 20 20`) has no emitters, and its direct irradiance is 0 everywhere
//   (LoadOptions::emitters gives its light an emission).
// - Ignored without a message: `vn`, `vt`, `vp`, `o`, `g`, `s`, `l` and `p` (lines and points have
//   no area), tinyobjloader's `t` / `vw`. Display attributes (`mg`, `bevel`, `c_interp`,
//   `d_interp`, `lod`, `usemap`, `maplib`, `shadow_obj`, `trace_obj`, `ctech`, `stech`) are
//   ignored with a warning.
//
// The structure (faces, their material, MTL files) is parsed by tinyobjloader. A validation pass
// over the same bytes reports, with file and line, what tinyobjloader would accept silently (it
// reads an unparsable number as 0 and ignores unknown statements), and supplies the vertex
// coordinates, read with std::from_chars (correctly rounded; tinyobjloader's own float parser
// rounds several times). The face lists of both are compared.
//
// ## Errors (nusselt::Error kBadFile, message "FILE:LINE: reason", faces also "face K")
//
// - the file cannot be read or is a folder ("PATH: is a folder, not an OBJ file"); a `mtllib`
//   none of whose files exists as a file ("material library 'm.mtl' not found" / "is a folder"),
//   or a `usemtl` naming no loaded material (unless LoadOptions::allow_missing_materials: then a
//   warning, and material -1); an MTL file that cannot be read; a NUL byte in the OBJ or an MTL
//   file (a binary file; the line it is on);
// - a malformed statement: a vertex that is not 3 (or 4, 6, 7) numbers, a face reference that is
//   not an integer, is 0 or out of range, a face with fewer than 3 references or more than 255
//   (tinyobjloader's limit), an unknown statement, free-form geometry (`curv`, `surf`, ...);
// - a NaN, infinite or overflowing coordinate; a `Kd` / `Ke` that is not a number, not finite or
//   negative, a `Kd` above 1 (a diffuse reflectance is in [0, 1]), an MTL statement before the
//   first `newmtl` (all with the MTL file and line);
// - a face that breaks the rules every reader applies (validate.h ValidateFace): fewer than 3
//   distinct vertices, zero area, a point visited twice, not a simple polygon, or non-planar
//   beyond LoadOptions::planarity_tolerance (unless allow_non_planar: then a warning). Note:
//   cornell-box/CornellBox-Original.obj's leftWall (face 4, line 62) is non-planar by 0.005
//   (1.8e-3 of its diameter 2.84) and cornell-box-mm's red wall (face 7, line 77) by 0.8 mm
//   (1.0e-3 of 784 mm): both load only with allow_non_planar.
// A file without faces is no error: the warning "PATH: no faces" (load.h RequireFaces). An MTL
// file without `newmtl` (empty, or comments only) defines no material. Warnings
// (Scene::warnings) never change the geometry. No message on any input says "internal:" (that
// would be a disagreement of the two passes, a bug; verify/fuzz/obj_fuzzer.cc fails on it).
#pragma once

#include <string>

#include "nusselt/scene/load.h"
#include "nusselt/scene/scene.h"

namespace nusselt::scene {

// Reads an OBJ file and the MTL files it names (relative names are resolved against the OBJ's
// folder), then applies options.two_sided and options.emitters (load.h ApplyMaterialOptions).
// Scene::source is `path` as given. Throws nusselt::Error kBadFile (see the file comment), or
// kBadOption for a planarity tolerance that is not finite and positive or a bad emitter override.
Scene LoadObj(const std::string& path, const LoadOptions& options = {});

}  // namespace nusselt::scene
