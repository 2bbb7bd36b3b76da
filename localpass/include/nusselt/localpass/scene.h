// nusselt/localpass/scene.h — a scene read from Wavefront OBJ + MTL: faces with their materials,
// validated for the exact pipeline.
//
// ## What is read
//
// - Faces (`f`) of any vertex count, kept as the polygons of the file (not triangulated unless
//   LoadOptions::triangulate), numbered 0, 1, ... in file order over all objects and groups (the
//   face index is the id every later stage reports). Vertex references `v`, `v/vt`, `v//vn`,
//   `v/vt/vn`, positive (1-based) or negative (relative); normals and texture coordinates are
//   not used. Front side: the side from which the vertices are counter-clockwise (OBJ convention).
// - Materials (`mtllib`, `usemtl`): MTL `Kd` (diffuse reflectance) and `Ke` (emission: an emitter's
//   radiosity, in the scene's units). Faces before any `usemtl`, or under a material without `Kd` /
//   `Ke`, get 0. `Ka` is NOT emission: a scene without `Ke` (e.g. cornell-box-mm, whose light has
//   only `Ka 20 20 20`) has no emitters, and its direct irradiance is 0 everywhere.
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
// - the file cannot be read; a `mtllib` none of whose files exists, or a `usemtl` naming no loaded
//   material (unless LoadOptions::allow_missing_materials: then a warning, and Kd = Ke = 0);
// - a malformed statement: a vertex that is not 3 (or 4, 6, 7) numbers, a face reference that is
//   not an integer, is 0 or out of range, a face with fewer than 3 references or more than 255
//   (tinyobjloader's limit), an unknown statement, free-form geometry (`curv`, `surf`, ...);
// - a NaN, infinite or overflowing coordinate; a non-finite or negative `Kd` / `Ke` (MTL numbers
//   are read by tinyobjloader, which turns an unparsable number into 0; no line is known for them);
// - a degenerate face: fewer than 3 distinct vertices, or zero area (all vertices collinear,
// exact), or one that visits the same point twice (repeated or revisited vertices);
// - a face that is not a simple polygon (edges crossing or touching; exact, in its plane);
// - a non-planar face: max over its vertices of the distance to the plane through the vertex
//   centroid with the face's Newell normal, greater than planarity_tolerance x the face's
//   diameter (largest vertex distance). Unless LoadOptions::allow_non_planar: then a warning, and
//   the exact pipeline splits the face into triangles (each exactly planar; hemisphere's
//   face_decomposition.h). Faces within the tolerance but not exactly planar are split the same
//   way, silently. Note: cornell-box/CornellBox-Original.obj's leftWall (face 4, line 62) is
//   non-planar by 0.005 (1.8e-3 of its diameter 2.84) and cornell-box-mm's red wall (face 7,
//   line 77) by 0.8 mm (1.0e-3 of 784 mm): both load only with allow_non_planar.
// Warnings (Scene::warnings) never change the geometry.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "nusselt/hemisphere/irradiance.h"
#include "nusselt/robust/predicates.h"

namespace nusselt::localpass {

using robust::Vec3;

struct Material {
  std::string name;
  Vec3 kd{0.0};  // MTL Kd, diffuse reflectance per channel (dimensionless)
  Vec3 ke{0.0};  // MTL Ke, emission: the radiosity an emitter adds (scene units)
};

struct Face {
  std::vector<Vec3> vertices;               // in file order (counter-clockwise seen from the front)
  std::vector<std::size_t> vertex_indices;  // 0-based indices into Scene::vertices
  // Only with LoadOptions::triangulate: ear-clipping triangles, indices into `vertices`.
  std::vector<std::array<std::size_t, 3>> triangles;
  int material = -1;  // index into Scene::materials; -1: none (Kd = Ke = 0)
  int line = 0;       // 1-based line of the `f` statement
  // Largest vertex distance from the face's plane over its diameter (0 for triangles).
  double non_planarity = 0.0;
};

struct Scene {
  std::string path;            // the OBJ file as given
  std::vector<Vec3> vertices;  // all `v` statements, in order
  std::vector<Face> faces;     // face k has index k
  std::vector<Material> materials;
  std::vector<std::string> warnings;  // "FILE:LINE: ..." where a line is known

  Vec3 Reflectance(const Face& f) const {
    return f.material < 0 ? Vec3(0.0) : materials[f.material].kd;
  }
  Vec3 Emission(const Face& f) const {
    return f.material < 0 ? Vec3(0.0) : materials[f.material].ke;
  }
  std::size_t EmitterCount() const;
};

struct LoadOptions {
  // Relative planarity tolerance (see the file comment). Default 1e-6.
  double planarity_tolerance = 1e-6;
  // false (default): a face beyond the tolerance is an error. true: a warning; the face is split
  // into triangles by the exact pipeline.
  bool allow_non_planar = false;
  // false (default): a missing MTL file or an undefined material is an error. true: a warning, and
  // the faces concerned get Kd = Ke = 0.
  bool allow_missing_materials = false;
  // false (default): faces stay polygons. true: also fill Face::triangles.
  bool triangulate = false;
};

// Reads an OBJ file and the MTL files it names (relative names are resolved against the OBJ's
// folder). Throws nusselt::Error kBadFile (see the file comment) or kBadOption for a tolerance that
// is not finite and positive.
Scene LoadObj(const std::string& path, const LoadOptions& options = {});

// The faces for direct illumination: radiosity B = Ke (emitters only; everything else occludes),
// id = face index. A triangulated face gives one SceneFace per triangle, with the face's id.
std::vector<hemisphere::SceneFace> DirectFaces(const Scene& scene);

}  // namespace nusselt::localpass
