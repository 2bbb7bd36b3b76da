// nusselt/localpass/camera.h — the pinhole camera of scene::Camera as primary rays.
//
// Frame: w = (look_at - eye) / |look_at - eye| is the view direction, u = (w x up) / |w x up|
// points to the image's right and v = u x w to its top (a right-handed camera: x right, y up,
// looking along -z of the camera frame, as OpenGL and Mitsuba). The image plane at distance 1
// spans tan(fov/2) above and below the view axis and tan(fov/2) * width / height to either side.
// Pixel (col, row), row 0 at the top, covers [col, col + 1) x [row, row + 1) in pixel units; the
// sample at offset (sx, sy) in [0, 1)^2 of that square has the direction
//   d = w + ((2 (col + sx) / width - 1) tan(fov/2) width/height) u + ((1 - 2 (row + sy) / height)
//   tan(fov/2)) v
// (not normalised). One sample per pixel is the pixel centre (sx = sy = 1/2).
//
// ## Several samples per pixel
//
// With spp = N > 1 the N offsets are stratified in both coordinates (N-rooks / Latin hypercube):
// sample i has sx = (i + jx_i) / N and sy = (pi(i) + jy_i) / N with pi a permutation of 0..N-1
// and jitters jx_i, jy_i in [0, 1). The permutation and jitters come from a counter-based hash
// of (pixel, i) (SplitMix64), so a pixel's samples do not depend on threads, tiles or the order
// pixels are rendered in: a tiled render equals a single one bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "nusselt/scene/scene.h"

namespace nusselt::localpass {

using robust::Vec3;

struct Ray {
  Vec3 origin{0.0};
  Vec3 direction{0.0};  // not normalised
};

class PinholeCamera {
 public:
  // Throws nusselt::Error kBadOption (the message names what is wrong) for: a non-finite eye,
  // look_at or up; eye == look_at; a zero up vector; up parallel to the view direction (the
  // sine of their angle below 1e-9: no usable image vertical); a field of view not in (0, 180)
  // degrees; width or height not positive.
  PinholeCamera(const scene::Camera& camera, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  const Vec3& eye() const { return eye_; }

  // The ray through offset (sx, sy) of pixel (col, row) (see the file comment).
  Ray Generate(int col, int row, double sx, double sy) const;

  // The spp sample offsets of pixel (col, row) (spp >= 1; one sample: the centre).
  std::vector<std::pair<double, double>> SampleOffsets(int col, int row, int spp) const;

 private:
  Vec3 eye_, u_, v_, w_;
  double tan_half_ = 0.0, aspect_ = 1.0;
  int width_ = 0, height_ = 0;
};

// Parses "ex,ey,ez,lx,ly,lz,ux,uy,uz,fov" (ten finite decimal numbers) into eye, look_at, up and
// the vertical field of view in degrees (width and height stay 0). Returns an empty string and
// sets *out, or the reason the text is malformed.
std::string ParseCamera(const std::string& text, scene::Camera* out);

}  // namespace nusselt::localpass
