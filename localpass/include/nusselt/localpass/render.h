// nusselt/localpass/render.h — the local pass as a frame: per pixel the visible point x, its
// normal N, reflectance rho and emission E, the irradiance H(x) from a pluggable gather, and the
// radiosity leaving x towards the camera,
//
//   B(x) = E(x) + rho(x) * H(x)                                        (paper eq. 1)
//
// per RGB channel (W m^-2; the image files turn it into radiance, image.h).
//
// ## The visible point
//
// Each pixel sample's ray (camera.h) is cast through the scene's faces (raycast.h). A ray that
// meets nothing leaves the sample black (B = H = 0; it is not a point). Otherwise x = Hit::x, and
// N = the face's unit geometric normal turned towards the ray's origin: x receives light on the
// side the camera sees. On the front side E and rho are the material's (scene.h); on the back
// side E = 0 and rho is the material's for a two-sided material, else 0 (a black back). A ray
// through an edge shared by two faces takes the face the ray caster reports (raycast.h: the
// lower t, then the lower face index).
//
// ## The gather
//
// A Gather computes H(x) for (x, N) and the statistics of how it did it. The implementations:
// BruteForceGather (below; scene::ExactScene over the scene's faces or the octree's patches, the
// reference), and in bounded_gather.h the exact pass over the octree (paper fig. 4, OctreeGather)
// and the error-bounded pass (fig. 6, bounded_gather.h). The frame does not know which one it runs.
//
// ## Samples, threads and tiles
//
// With spp samples a pixel's B and H are the means over its samples (misses count as 0) and its
// statistics are means over the samples that hit (fully_covered: every such sample ended on full
// coverage). Pixels are rendered in square tiles of 16 x 16 by `threads` threads taking tiles in
// order; each pixel's result depends only on the pixel (camera.h: samples from a counter hash),
// so the frame does not depend on the thread count or on the band a --tile run renders.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nusselt/localpass/camera.h"
#include "nusselt/localpass/raycast.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/scene.h"

namespace nusselt::localpass {

// What one gather reports besides H. Counts are of what this point's pass did.
struct GatherStats {
  double patches_projected = 0;  // distinct patches taken from the leaves (octree/gather.h)
  double voxels_projected = 0;   // octree leaves whose patches were projected (0: brute force)
  double voxels_covered = 0;     // voxels skipped because their silhouette was covered
  double covered = 0;            // form factor of the covered region (1: hemisphere covered)
  bool fully_covered = false;    // the pass ended on topological full coverage
  // Error-bounded pass only (0 otherwise): the sum of the sizes (largest channel) of the bounds
  // of every leaf with patches, of those projected, and the sizes of what the projected leaves
  // actually contributed; leaves whose contribution exceeded their bound in some channel.
  double bound_total = 0, bound_projected = 0, contributed = 0;
  double bound_violations = 0;
};

struct GatherResult {
  Vec3 H{0.0};
  GatherStats stats;
};

class Gather {
 public:
  virtual ~Gather() = default;
  // H at x with normal n (unit). Must be callable from several threads at once. face: the scene
  // face x lies on (the face a primary ray hit), or -1 for a point on no face. A gather may leave
  // that face out altogether (neither projected nor occluding): x lies in its plane, so it
  // contributes nothing and hides nothing, and leaving it out keeps a hit point a few ulps
  // behind the rounded plane of one of its patches (or a non-planar face's own pieces) from
  // covering x's hemisphere from behind. The octree passes do; the brute force, the reference,
  // does not (its exact side rules on the face's own plane see it edge-on).
  virtual GatherResult Irradiance(const Vec3& x, const Vec3& n, int face) const = 0;
  // What the frame's JSON calls it ("brute-force", "exact", "bounded").
  virtual std::string name() const = 0;
};

// H by brute force over the faces of an ExactScene (scene/exact_scene.h): every face front to
// back through one coverage BSP, stopping on full coverage. The reference of every other gather.
class BruteForceGather final : public Gather {
 public:
  explicit BruteForceGather(std::shared_ptr<const scene::ExactScene> exact)
      : exact_(std::move(exact)) {}
  GatherResult Irradiance(const Vec3& x, const Vec3& n, int face) const override;
  std::string name() const override { return "brute-force"; }

 private:
  std::shared_ptr<const scene::ExactScene> exact_;
};

struct RenderOptions {
  int spp = 1;      // samples per pixel, >= 1 (1: the pixel centre)
  int threads = 0;  // >= 0; 0: std::thread::hardware_concurrency()
  // The band of rows rendered: [row_begin, row_end) (default: all rows; row_end < 0: height).
  int row_begin = 0, row_end = -1;
  // Called on the calling thread about every 100 ms and at the end with (pixels done, pixels
  // in the band). May be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

// One sample that saw a surface: the x, N and H the gather used.
struct PointSample {
  Vec3 p{0.0}, n{0.0}, H{0.0};
};

struct PixelResult {
  bool hit = false;                  // some sample saw a surface
  Vec3 B{0.0};                       // mean over samples of E + rho H (eq. 1)
  Vec3 H{0.0};                       // mean over samples of H
  GatherStats stats;                 // means over the samples that hit (see the file comment)
  std::vector<PointSample> samples;  // the samples that hit, in sample order
};

struct Frame {
  int width = 0, height = 0;
  int row_begin = 0, row_end = 0;   // the rows held
  std::vector<PixelResult> pixels;  // (row - row_begin) * width + col
  double seconds = 0.0;             // wall time of the pixels (not of the preparation)
  const PixelResult& at(int col, int row) const {
    return pixels[static_cast<std::size_t>(row - row_begin) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(col)];
  }
};

// Renders rows [row_begin, row_end) of the camera's image. Throws nusselt::Error kBadOption for
// spp < 1, threads < 0 or a band outside the image; what the gather throws for a point (with the
// pixel named).
Frame Render(const scene::Scene& scene, const Raycaster& raycaster, const PinholeCamera& camera,
             const Gather& gather, const RenderOptions& options);

}  // namespace nusselt::localpass
