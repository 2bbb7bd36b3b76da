// nusselt/scene/scene.h — the one scene model every stage takes: planar faces with materials
// (diffuse reflectance, emission, sidedness) and an optional pinhole camera.
//
// Every reader (OBJ + MTL in obj.h, Mitsuba XML in mitsuba.h, the built-in scenes in builtin.h)
// produces a Scene; the octree, the global pass, the local pass and the verification all read
// it. Nothing below this layer knows about files or materials: the hemisphere layer sees convex
// planar polygons only (hemisphere/polygon_bsp.h), and ExactScene (exact_scene.h) turns faces
// and their radiosities into those.
//
// ## Units and conventions
//
// - Lengths in the scene's units (metres for the built-in scenes). A face is a simple planar
//   polygon of three or more vertices, counter-clockwise seen from its FRONT side (the OBJ
//   convention; its normal (v1 - v0) x (v2 - v0), for a convex face, points to the front).
// - Radiometry is diffuse and per RGB channel. `emission` is the radiosity E a face emits from
//   its front side (W m^-2; for a Lambertian emitter of radiance L, E = pi L). `reflectance` is
//   the diffuse reflectance rho in [0, 1]. The radiosity leaving a side is B = E + rho H
//   (paper eq. 1), H the irradiance arriving at that side.
// - Sides: the front side reflects and emits. The back side is black (reflects nothing, emits
//   nothing, still occludes) unless the material is two-sided: then it reflects with the same
//   rho, and emits nothing (as Mitsuba's `twosided` BSDF with a one-sided `area` emitter).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nusselt/robust/predicates.h"

namespace nusselt::scene {

using robust::Vec3;

// Where something was read from, for messages: "FILE:LINE" (line 0: no line known, "FILE").
struct SourceLocation {
  std::string file;
  int line = 0;
  std::string ToString() const;
};

struct Material {
  std::string name;
  Vec3 reflectance{0.0};   // diffuse rho per channel, each in [0, 1]
  Vec3 emission{0.0};      // E per channel, >= 0, emitted by the front side (W m^-2)
  bool two_sided = false;  // the back side reflects too (with the same rho); see the file comment
  SourceLocation where{};  // MTL `newmtl` line, XML element
};

struct Face {
  std::vector<Vec3> vertices;  // simple, planar, counter-clockwise seen from the front
  int material = -1;           // index into Scene::materials; -1: black and one-sided
  SourceLocation where{};      // OBJ `f` line, XML shape element
};

// A pinhole camera. The image plane is perpendicular to the view direction look_at - eye; `up`
// gives the image's vertical (it must not be parallel to the view direction); the vertical
// field of view spans the image height. Pixel (col, row), row 0 at the top, looks through the
// point at (col + 0.5, row + 0.5) of the image in pixel units.
struct Camera {
  Vec3 eye{0.0};
  Vec3 look_at{0.0, 0.0, -1.0};
  Vec3 up{0.0, 1.0, 0.0};
  double vertical_fov_degrees = 45.0;  // in (0, 180)
  int width = 0, height = 0;           // the image size the scene asks for; 0: not given
};

struct Scene {
  std::string source;  // the file as given, or "builtin:NAME"
  std::vector<Face> faces;
  std::vector<Material> materials;
  std::optional<Camera> camera;       // the scene's own default view, when it has one
  std::vector<std::string> warnings;  // "FILE:LINE: ..." where a line is known

  // The material of face f (nullptr for material -1).
  const Material* MaterialOf(const Face& f) const {
    return f.material < 0 ? nullptr : &materials[static_cast<std::size_t>(f.material)];
  }
  Vec3 Reflectance(const Face& f) const;  // rho of the front side (0 without a material)
  Vec3 Emission(const Face& f) const;     // E of the front side (0 without a material)
  bool TwoSided(const Face& f) const;     // the back side reflects too
  // Faces with a non-zero emission in some channel.
  std::size_t EmitterCount() const;
};

}  // namespace nusselt::scene
