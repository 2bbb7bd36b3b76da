// scene/src/builtin.cc — the built-in scenes (builtin.h): the living room, built from
// axis-aligned boxes and rectangles whose coordinates are multiples of 1/1024 m.
#include "nusselt/scene/builtin.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <glm/common.hpp>

#include "nusselt/robust/error.h"
#include "nusselt/scene/validate.h"
#include "readers.h"

namespace nusselt::scene {
namespace {

constexpr const char* kLivingRoom = "living-room";

// Lengths are written in metres and snapped to the 1/1024 m grid (exact in doubles: |v| < 2^43
// grid steps), so every box face is exactly planar and faces that should meet do so exactly.
double G(double metres) { return std::round(metres * 1024.0) / 1024.0; }

// Faces a box leaves out (the ones lying on the floor or against a wall, or on another piece).
enum Side : unsigned {
  kXMinus = 1u << 0,
  kXPlus = 1u << 1,
  kYMinus = 1u << 2,
  kYPlus = 1u << 3,
  kZMinus = 1u << 4,
  kZPlus = 1u << 5,
};

class Builder {
 public:
  explicit Builder(std::string source) : source_(std::move(source)) {}

  int Material(const std::string& name, Vec3 rho, Vec3 emission = Vec3(0.0)) {
    scene_.materials.push_back(
        scene::Material{name, rho, emission, false, SourceLocation{source_, 0}});
    return static_cast<int>(scene_.materials.size()) - 1;
  }
  void Part(const std::string& name) { part_ = source_ + " (" + name + ")"; }

  // The rectangle in the plane p[axis] = c spanning u in [u0, u1], v in [v0, v1], where
  // u = p[(axis + 1) % 3] and v = p[(axis + 2) % 3] (so e_u x e_v = e_axis), facing +axis when
  // `positive`, else -axis. Coordinates in metres (snapped).
  void Rect(int axis, bool positive, double c, double u0, double u1, double v0, double v1,
            int material) {
    c = G(c), u0 = G(u0), u1 = G(u1), v0 = G(v0), v1 = G(v1);
    const auto at = [&](double u, double v) {
      Vec3 p(0.0);
      p[axis] = c;
      p[(axis + 1) % 3] = u;
      p[(axis + 2) % 3] = v;
      return p;
    };
    Face f;
    f.material = material;
    f.where = SourceLocation{part_, 0};
    if (positive) {
      f.vertices = {at(u0, v0), at(u1, v0), at(u1, v1), at(u0, v1)};
    } else {
      f.vertices = {at(u0, v0), at(u0, v1), at(u1, v1), at(u1, v0)};
    }
    scene_.faces.push_back(std::move(f));
  }

  // The rectangle [u0, u1] x [v0, v1] of the plane minus the given holes (each {u0, u1, v0, v1},
  // inside the rectangle, not overlapping), tiled into bands of constant v: the tiles meet the
  // holes' rims and each other along shared edges and T-junctions.
  void RectWithHoles(int axis, bool positive, double c, double u0, double u1, double v0, double v1,
                     std::vector<std::array<double, 4>> holes, int material) {
    std::vector<double> vs = {v0, v1};
    for (const auto& h : holes) vs.insert(vs.end(), {h[2], h[3]});
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
    std::sort(holes.begin(), holes.end());
    for (std::size_t b = 0; b + 1 < vs.size(); ++b) {
      const double lo = vs[b], hi = vs[b + 1];
      double u = u0;
      for (const auto& h : holes) {
        if (h[2] <= lo && h[3] >= hi) {  // the hole spans this band
          if (h[0] > u) Rect(axis, positive, c, u, h[0], lo, hi, material);
          u = h[1];
        }
      }
      if (u1 > u) Rect(axis, positive, c, u, u1, lo, hi, material);
    }
  }

  // The axis-aligned box [lo, hi] with outward faces, less the sides in `skip` (Side bits).
  // `materials` per side: -x, +x, -y, +y, -z, +z (or one material for all).
  void Box(Vec3 lo, Vec3 hi, int material, unsigned skip = 0) {
    Box(lo, hi, {material, material, material, material, material, material}, skip);
  }
  void Box(Vec3 lo, Vec3 hi, std::array<int, 6> materials, unsigned skip = 0) {
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int s = 0; s < 2; ++s) {
        if (skip & (1u << (2 * axis + s))) continue;
        Rect(axis, s == 1, s == 1 ? hi[axis] : lo[axis], lo[u], hi[u], lo[v], hi[v],
             materials[static_cast<std::size_t>(2 * axis + s)]);
      }
    }
  }

  Scene Take() { return std::move(scene_); }

 private:
  std::string source_;
  std::string part_;
  Scene scene_;
};

// Boxes in a piece's own frame, placed by a quarter turn about y and a translation (both exact
// on the grid): local +z is the piece's front.
struct Placement {
  Vec3 origin{0.0};
  int quarter_turns = 0;  // counter-clockwise seen from above: local +z turns towards +x

  Vec3 Map(const Vec3& p) const {
    Vec3 q = p;
    for (int k = 0; k < ((quarter_turns % 4) + 4) % 4; ++k) q = Vec3(q.z, q.y, -q.x);
    return q + origin;
  }
  // The local skip mask in world sides.
  unsigned MapSkip(unsigned skip) const {
    unsigned out = skip & (kYMinus | kYPlus);
    // Local side directions -x, +x, -z, +z as vectors, turned like points.
    const std::array<std::pair<unsigned, Vec3>, 4> sides = {{{kXMinus, Vec3(-1, 0, 0)},
                                                             {kXPlus, Vec3(1, 0, 0)},
                                                             {kZMinus, Vec3(0, 0, -1)},
                                                             {kZPlus, Vec3(0, 0, 1)}}};
    for (const auto& [bit, dir] : sides) {
      if (!(skip & bit)) continue;
      const Vec3 d = Map(dir) - Map(Vec3(0.0));
      if (d.x < 0) out |= kXMinus;
      if (d.x > 0) out |= kXPlus;
      if (d.z < 0) out |= kZMinus;
      if (d.z > 0) out |= kZPlus;
    }
    return out;
  }
};

void PlacedBox(Builder& b, const Placement& at, Vec3 lo, Vec3 hi, int material, unsigned skip = 0) {
  lo = Vec3(G(lo.x), G(lo.y), G(lo.z));
  hi = Vec3(G(hi.x), G(hi.y), G(hi.z));
  const Vec3 p = at.Map(lo), q = at.Map(hi);
  b.Box(glm::min(p, q), glm::max(p, q), material, at.MapSkip(skip));
}

// A deterministic stream for the books (splitmix64: integer arithmetic only).
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : s_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int Below(int n) { return static_cast<int>(Next() % static_cast<std::uint64_t>(n)); }

 private:
  std::uint64_t s_;
};

Scene LivingRoom(const std::string& source) {
  Builder b(source);
  constexpr double W = 6.0, H = 2.625, D = 4.5;

  // Materials: diffuse reflectance rho, emission E (front side).
  const int wall = b.Material("wall", Vec3(0.80, 0.76, 0.68));
  const int accent = b.Material("wall_terracotta", Vec3(0.72, 0.34, 0.22));
  const int ceiling = b.Material("ceiling", Vec3(0.85, 0.85, 0.84));
  const std::array<int, 3> oak = {b.Material("oak_1", Vec3(0.56, 0.38, 0.22)),
                                  b.Material("oak_2", Vec3(0.50, 0.33, 0.19)),
                                  b.Material("oak_3", Vec3(0.61, 0.43, 0.26))};
  const int rug_field = b.Material("rug_blue", Vec3(0.12, 0.20, 0.55));
  const int rug_border = b.Material("rug_cream", Vec3(0.80, 0.72, 0.50));
  const int sofa = b.Material("sofa_red", Vec3(0.65, 0.12, 0.10));
  const int cushion = b.Material("cushion_mustard", Vec3(0.78, 0.60, 0.16));
  const int armchair = b.Material("armchair_green", Vec3(0.20, 0.50, 0.25));
  const int wood_dark = b.Material("wood_dark", Vec3(0.30, 0.18, 0.10));
  const int wood_light = b.Material("wood_light", Vec3(0.66, 0.50, 0.32));
  const int white = b.Material("white_paint", Vec3(0.85, 0.84, 0.80));
  const int door = b.Material("door", Vec3(0.45, 0.30, 0.18));
  const int metal = b.Material("metal", Vec3(0.55, 0.55, 0.56));
  const int black = b.Material("black", Vec3(0.04, 0.04, 0.04));
  const int screen = b.Material("tv_screen", Vec3(0.02, 0.02, 0.03));
  const int daylight = b.Material("window_daylight", Vec3(0.04), Vec3(24.0, 26.0, 30.0));
  const int ceiling_lamp = b.Material("ceiling_lamp", Vec3(0.80), Vec3(64.0, 58.0, 50.0));
  const int lamp_shade =
      b.Material("floor_lamp_shade", Vec3(0.80, 0.70, 0.50), Vec3(40.0, 30.0, 18.0));
  const int lamp_white = b.Material("lamp_white", Vec3(0.82, 0.80, 0.76));
  const std::array<int, 8> book = {
      b.Material("book_red", Vec3(0.62, 0.10, 0.09)),
      b.Material("book_blue", Vec3(0.10, 0.18, 0.52)),
      b.Material("book_green", Vec3(0.12, 0.42, 0.20)),
      b.Material("book_yellow", Vec3(0.80, 0.66, 0.18)),
      b.Material("book_white", Vec3(0.82, 0.80, 0.74)),
      b.Material("book_black", Vec3(0.06, 0.06, 0.07)),
      b.Material("book_orange", Vec3(0.80, 0.38, 0.10)),
      b.Material("book_purple", Vec3(0.36, 0.14, 0.42)),
  };
  const std::array<int, 6> paint = {
      b.Material("paint_red", Vec3(0.75, 0.10, 0.08)),
      b.Material("paint_blue", Vec3(0.08, 0.20, 0.65)),
      b.Material("paint_yellow", Vec3(0.88, 0.75, 0.12)),
      b.Material("paint_white", Vec3(0.88, 0.87, 0.84)),
      b.Material("paint_sky", Vec3(0.45, 0.62, 0.82)),
      b.Material("paint_grass", Vec3(0.25, 0.55, 0.18)),
  };

  // Openings: the window in the wall z = 0, the door in the wall x = 0.
  constexpr double wx0 = 2.25, wx1 = 4.25, wy0 = 0.875, wy1 = 2.25;  // window (x, y)
  constexpr double dz0 = 3.625, dz1 = 4.4375, dy1 = 2.0625;          // door (z, y from 0)

  // The rug first: coplanar with the floor and in front of it (see builtin.h).
  b.Part("rug");
  constexpr double rx0 = 1.0, rx1 = 3.25, rz0 = 1.5, rz1 = 3.5, rb = 0.125;  // border width
  // Floor plane y = 0 facing up: axis 1, u = z, v = x.
  b.Rect(1, true, 0.0, rz0 + rb, rz1 - rb, rx0 + rb, rx1 - rb, rug_field);
  b.Rect(1, true, 0.0, rz0, rz1, rx0, rx0 + rb, rug_border);
  b.Rect(1, true, 0.0, rz0, rz1, rx1 - rb, rx1, rug_border);
  b.Rect(1, true, 0.0, rz0, rz0 + rb, rx0 + rb, rx1 - rb, rug_border);
  b.Rect(1, true, 0.0, rz1 - rb, rz1, rx0 + rb, rx1 - rb, rug_border);

  // The shell, facing in.
  b.Part("floor");
  constexpr int kPlanks = 24;  // along x, 0.1875 m wide
  for (int k = 0; k < kPlanks; ++k) {
    const double z0 = D * k / kPlanks, z1 = D * (k + 1) / kPlanks;
    b.Rect(1, true, 0.0, z0, z1, 0.0, W, oak[static_cast<std::size_t>((k * 7) % 3)]);
  }
  b.Part("ceiling");
  b.Rect(1, false, H, 0.0, D, 0.0, W, ceiling);
  b.Part("wall z=0");  // plane z = 0 facing +z: axis 2, u = x, v = y
  b.RectWithHoles(2, true, 0.0, 0.0, W, 0.0, H, {{wx0, wx1, wy0, wy1}}, wall);
  b.Part("wall z=4.5");
  b.Rect(2, false, D, 0.0, W, 0.0, H, wall);
  b.Part("wall x=0");  // plane x = 0 facing +x: axis 0, u = y, v = z
  b.RectWithHoles(0, true, 0.0, 0.0, H, 0.0, D, {{0.0, dy1, dz0, dz1}}, accent);
  b.Part("wall x=6");
  b.Rect(0, false, W, 0.0, H, 0.0, D, wall);

  // The window: pane (emitter) filling the opening, frame, mullions and sill in front of it.
  b.Part("window pane");
  b.Rect(2, true, 0.0, wx0, wx1, wy0, wy1, daylight);
  b.Part("window frame");
  constexpr double fw = 0.0625, fd = 0.0625;  // frame width and depth
  b.Box(Vec3(wx0 - fw, wy0, 0), Vec3(wx0, wy1, fd), white, kZMinus | kYMinus);
  b.Box(Vec3(wx1, wy0, 0), Vec3(wx1 + fw, wy1, fd), white, kZMinus | kYMinus);
  b.Box(Vec3(wx0 - fw, wy1, 0), Vec3(wx1 + fw, wy1 + fw, fd), white, kZMinus);
  b.Part("window sill");
  b.Box(Vec3(wx0 - 2 * fw, wy0 - fw, 0), Vec3(wx1 + 2 * fw, wy0, 0.1875), white, kZMinus);
  b.Part("window mullions");
  constexpr double mx = 0.5 * (wx0 + wx1), my = 1.5625, mw = 0.03125, md = 0.046875;
  b.Box(Vec3(mx - mw, wy0, 0), Vec3(mx + mw, wy1, md), white, kZMinus | kYMinus | kYPlus);
  b.Box(Vec3(wx0, my - mw, 0), Vec3(mx - mw, my + mw, md), white, kZMinus | kXMinus | kXPlus);
  b.Box(Vec3(mx + mw, my - mw, 0), Vec3(wx1, my + mw, md), white, kZMinus | kXMinus | kXPlus);

  // The door: leaf filling the opening (closed), raised panels, frame, handle.
  b.Part("door");
  b.Rect(0, true, 0.0, 0.0, dy1, dz0, dz1, door);
  b.Part("door panels");
  constexpr double pd = 0.015625;
  b.Box(Vec3(0, 0.25, dz0 + 0.125), Vec3(pd, 0.875, dz1 - 0.125), door, kXMinus);
  b.Box(Vec3(0, 1.125, dz0 + 0.125), Vec3(pd, 1.875, dz1 - 0.125), door, kXMinus);
  b.Part("door frame");
  constexpr double jw = 0.0625, jd = 0.03125;
  b.Box(Vec3(0, 0, dz0 - jw), Vec3(jd, dy1, dz0), white, kXMinus | kYMinus);
  b.Box(Vec3(0, 0, dz1), Vec3(jd, dy1, D), white, kXMinus | kYMinus | kZPlus);
  b.Box(Vec3(0, dy1, dz0 - jw), Vec3(jd, dy1 + jw, D), white, kXMinus | kZPlus);
  b.Part("door handle");
  b.Box(Vec3(0, 0.9375, dz0 + 0.046875), Vec3(0.0078125, 1.0625, dz0 + 0.09375), metal, kXMinus);
  b.Box(Vec3(0.0078125, 0.984375, dz0 + 0.0625), Vec3(0.0625, 1.015625, dz0 + 0.1875), metal);

  // Sofa against the wall x = 0, facing +x.
  b.Part("sofa");
  constexpr double sz0 = 1.5, sz1 = 3.5, sx1 = 0.9375, leg = 0.09375;
  for (const double z : {sz0, sz1 - 0.0625}) {
    for (const double x : {0.0625, sx1 - 0.125}) {
      b.Box(Vec3(x, 0, z), Vec3(x + 0.0625, leg, z + 0.0625), wood_dark, kYMinus | kYPlus);
    }
  }
  b.Box(Vec3(0, leg, sz0), Vec3(sx1, 0.40625, sz1), sofa, kXMinus);
  constexpr double az = 0.21875;  // arm width
  b.Box(Vec3(0, 0.40625, sz0), Vec3(sx1, 0.6875, sz0 + az), sofa, kXMinus | kYMinus);
  b.Box(Vec3(0, 0.40625, sz1 - az), Vec3(sx1, 0.6875, sz1), sofa, kXMinus | kYMinus);
  b.Box(Vec3(0, 0.40625, sz0 + az), Vec3(0.21875, 0.90625, sz1 - az), sofa, kXMinus | kYMinus);
  for (int k = 0; k < 3; ++k) {
    const double z0 = sz0 + az + (sz1 - sz0 - 2 * az) * k / 3;
    const double z1 = sz0 + az + (sz1 - sz0 - 2 * az) * (k + 1) / 3;
    b.Part("sofa cushions");
    b.Box(Vec3(0.21875, 0.40625, z0), Vec3(sx1 - 0.03125, 0.53125, z1), cushion, kXMinus | kYMinus);
    b.Box(Vec3(0.21875, 0.53125, z0), Vec3(0.375, 0.84375, z1), cushion, kXMinus | kYMinus);
  }

  // Two armchairs facing the coffee table. Local frame: width 0.8125 (x), depth 0.8125 (z),
  // front at z = 0.8125.
  const auto armchair_at = [&](const Placement& at) {
    b.Part("armchair");
    constexpr double w = 0.8125, d = 0.8125, l = 0.0625;
    for (const double z : {0.0, d - l}) {
      for (const double x : {0.0, w - l}) {
        PlacedBox(b, at, Vec3(x, 0, z), Vec3(x + l, leg, z + l), wood_dark, kYMinus | kYPlus);
      }
    }
    PlacedBox(b, at, Vec3(0, leg, 0), Vec3(w, 0.375, d), armchair);
    PlacedBox(b, at, Vec3(0, 0.375, 0), Vec3(0.15625, 0.625, d), armchair, kYMinus);
    PlacedBox(b, at, Vec3(w - 0.15625, 0.375, 0), Vec3(w, 0.625, d), armchair, kYMinus);
    PlacedBox(b, at, Vec3(0.15625, 0.375, 0), Vec3(w - 0.15625, 0.875, 0.1875), armchair, kYMinus);
    PlacedBox(b, at, Vec3(0.15625, 0.375, 0.1875), Vec3(w - 0.15625, 0.5, d), cushion,
              kYMinus | kXMinus | kXPlus);
  };
  armchair_at(Placement{Vec3(1.5, 0, 0.5), 0});         // faces +z
  armchair_at(Placement{Vec3(3.6875, 0, 2.0625), -1});  // faces -x

  // Coffee table on the rug.
  b.Part("coffee table");
  constexpr double cx0 = 1.4375, cx1 = 2.4375, cz0 = 2.125, cz1 = 2.875, ch = 0.40625;
  b.Box(Vec3(cx0, ch - 0.046875, cz0), Vec3(cx1, ch, cz1), wood_light);
  for (const double z : {cz0 + 0.0625, cz1 - 0.125}) {
    for (const double x : {cx0 + 0.0625, cx1 - 0.125}) {
      b.Box(Vec3(x, 0, z), Vec3(x + 0.0625, ch - 0.046875, z + 0.0625), wood_light,
            kYMinus | kYPlus);
    }
  }

  // Dining table with four chairs (local chair frame: 0.4375 square, front at z = 0.4375).
  b.Part("dining table");
  constexpr double tx0 = 4.25, tx1 = 5.5, tz0 = 0.625, tz1 = 1.625, th = 0.75;
  b.Box(Vec3(tx0, th - 0.03125, tz0), Vec3(tx1, th, tz1), wood_dark);
  for (const double z : {tz0 + 0.03125, tz1 - 0.09375}) {
    for (const double x : {tx0 + 0.03125, tx1 - 0.09375}) {
      b.Box(Vec3(x, 0, z), Vec3(x + 0.0625, th - 0.03125, z + 0.0625), wood_dark, kYMinus | kYPlus);
    }
  }
  const auto chair_at = [&](const Placement& at) {
    b.Part("dining chair");
    constexpr double w = 0.4375, d = 0.4375, l = 0.03125, seat = 0.4375;
    for (const double z : {0.0, d - l}) {
      for (const double x : {0.0, w - l}) {
        PlacedBox(b, at, Vec3(x, 0, z), Vec3(x + l, seat, z + l), wood_light, kYMinus | kYPlus);
      }
    }
    PlacedBox(b, at, Vec3(0, seat, 0), Vec3(w, seat + 0.03125, d), wood_light);
    for (const double x : {0.0, w - l}) {
      PlacedBox(b, at, Vec3(x, seat + 0.03125, 0), Vec3(x + l, 0.90625, l), wood_light, kYMinus);
    }
    PlacedBox(b, at, Vec3(l, 0.6875, 0), Vec3(w - l, 0.875, l), wood_light, kXMinus | kXPlus);
  };
  chair_at(Placement{Vec3(4.34375, 0, 0.25), 0});          // faces +z
  chair_at(Placement{Vec3(4.96875, 0, 0.25), 0});          // faces +z
  chair_at(Placement{Vec3(4.34375 + 0.4375, 0, 2.0), 2});  // faces -z
  chair_at(Placement{Vec3(4.96875 + 0.4375, 0, 2.0), 2});  // faces -z

  // Bookshelf against the wall z = 0, with books.
  b.Part("bookshelf");
  constexpr double bx0 = 0.25, bx1 = 1.75, bz1 = 0.375, bh = 2.0, t = 0.03125;
  b.Box(Vec3(bx0, 0, 0), Vec3(bx0 + t, bh - t, bz1), wood_light, kYMinus | kZMinus);
  b.Box(Vec3(bx1 - t, 0, 0), Vec3(bx1, bh - t, bz1), wood_light, kYMinus | kZMinus);
  b.Box(Vec3(bx0, bh - t, 0), Vec3(bx1, bh, bz1), wood_light, kZMinus);
  b.Box(Vec3(bx0 + t, 0, 0), Vec3(bx1 - t, 0.09375, bz1), wood_light,
        kYMinus | kZMinus | kXMinus | kXPlus);
  const std::array<double, 5> row_bottom = {0.09375, 0.5, 0.875, 1.25, 1.625};
  for (std::size_t r = 1; r < row_bottom.size(); ++r) {
    b.Box(Vec3(bx0 + t, row_bottom[r] - t, 0), Vec3(bx1 - t, row_bottom[r], bz1), wood_light,
          kZMinus | kXMinus | kXPlus);
  }
  Stream books(20240917);
  for (std::size_t r = 0; r < row_bottom.size(); ++r) {
    b.Part("books");
    const double y0 = row_bottom[r];
    const double room = (r + 1 < row_bottom.size() ? row_bottom[r + 1] - t : bh - t) - y0;
    // Books in grid units from the left side, a gap of 0 to 3 units between them; each row is
    // filled to between 55 % and 85 % of its width, leaving a free end.
    int x = static_cast<int>(std::lround((bx0 + t) * 1024)) + 8;
    const int end = static_cast<int>(std::lround((bx1 - t) * 1024));
    const int fill = x + (end - x) * (55 + books.Below(31)) / 100;
    while (true) {
      const int width = 22 + books.Below(26);  // 21 to 46 mm
      if (x + width > fill) break;
      const double height = std::min(room - 0.03125, (190 + books.Below(110)) / 1024.0);
      const double depth = (160 + books.Below(90)) / 1024.0;
      const int colour = books.Below(static_cast<int>(book.size()));
      b.Box(Vec3(x / 1024.0, y0, 0.03125), Vec3((x + width) / 1024.0, y0 + height, 0.03125 + depth),
            book[static_cast<std::size_t>(colour)], kYMinus);
      x += width + books.Below(4);
    }
  }

  // TV cabinet against the wall x = 6, with drawers and the TV on it.
  b.Part("tv cabinet");
  constexpr double kz0 = 2.0, kz1 = 3.25, kx0 = 5.5, kh = 0.5;
  b.Box(Vec3(kx0, 0.0625, kz0), Vec3(W, kh, kz1), wood_dark, kXPlus);
  b.Box(Vec3(kx0 + 0.03125, 0, kz0 + 0.03125), Vec3(W, 0.0625, kz1 - 0.03125), black,
        kXPlus | kYMinus | kYPlus);
  for (int k = 0; k < 3; ++k) {
    b.Part("tv cabinet drawers");
    const double z0 = kz0 + 0.0625 + 0.40625 * k, z1 = z0 + 0.375;
    b.Box(Vec3(kx0 - 0.015625, 0.125, z0), Vec3(kx0, 0.4375, z1), wood_light, kXPlus);
    b.Box(Vec3(kx0 - 0.046875, 0.34375, z0 + 0.125), Vec3(kx0 - 0.015625, 0.375, z1 - 0.125), metal,
          kXPlus);
  }
  b.Part("tv");
  b.Box(Vec3(5.6875, kh, 2.375), Vec3(5.875, kh + 0.03125, 2.875), black, kYMinus);
  b.Box(Vec3(5.75, kh + 0.03125, 2.59375), Vec3(5.8125, 0.6875, 2.65625), black, kYMinus | kYPlus);
  b.Box(Vec3(5.75, 0.6875, 2.0625), Vec3(5.8125, 1.3125, 3.1875), black);
  b.Part("tv screen");  // 1/1024 m in front of the TV's face
  b.Rect(0, false, 5.75 - 1.0 / 1024, 0.71875, 1.28125, 2.09375, 3.15625, screen);

  // Ceiling lamp: canopy, cord, shade whose lower face is the emitting diffuser.
  b.Part("ceiling lamp");
  constexpr double lx = 3.0, lz = 2.25;
  b.Box(Vec3(lx - 0.0625, H - 0.03125, lz - 0.0625), Vec3(lx + 0.0625, H, lz + 0.0625), lamp_white,
        kYPlus);
  b.Box(Vec3(lx - 0.0078125, 2.25, lz - 0.0078125),
        Vec3(lx + 0.0078125, H - 0.03125, lz + 0.0078125), metal, kYMinus | kYPlus);
  b.Box(Vec3(lx - 0.25, 2.0625, lz - 0.25), Vec3(lx + 0.25, 2.25, lz + 0.25),
        {lamp_white, lamp_white, ceiling_lamp, lamp_white, lamp_white, lamp_white});

  // Floor lamp between the bookshelf and the sofa: base, pole, shade whose sides emit.
  b.Part("floor lamp");
  constexpr double fx = 0.4375, fz = 0.9375;
  b.Box(Vec3(fx - 0.125, 0, fz - 0.125), Vec3(fx + 0.125, 0.03125, fz + 0.125), metal, kYMinus);
  b.Box(Vec3(fx - 0.015625, 0.03125, fz - 0.015625), Vec3(fx + 0.015625, 1.375, fz + 0.015625),
        metal, kYMinus | kYPlus);
  b.Box(Vec3(fx - 0.1875, 1.375, fz - 0.1875), Vec3(fx + 0.1875, 1.6875, fz + 0.1875),
        {lamp_shade, lamp_shade, lamp_white, lamp_white, lamp_shade, lamp_shade});

  // Pictures: a frame of four bars around a canvas of coloured blocks, hung on a wall. `axis`,
  // `positive`, `c`: the wall plane (facing into the room); u, v ranges on it. The canvas lies
  // 1/64 m in front of the wall, the bars 1/32 m.
  const auto picture = [&](int axis, bool positive, double c, double u0, double u1, double v0,
                           double v1, const std::vector<std::array<double, 5>>& blocks) {
    b.Part("picture");
    const double s = positive ? 1.0 : -1.0, bar = 0.046875;
    const auto box = [&](double a0, double a1, double b0, double b1, unsigned extra_skip) {
      Vec3 lo(0.0), hi(0.0);
      lo[axis] = std::min(c, c + s * 0.03125);
      hi[axis] = std::max(c, c + s * 0.03125);
      lo[(axis + 1) % 3] = a0, hi[(axis + 1) % 3] = a1;
      lo[(axis + 2) % 3] = b0, hi[(axis + 2) % 3] = b1;
      const unsigned wall_side = 1u << (2 * axis + (positive ? 0 : 1));
      b.Box(lo, hi, wood_dark, wall_side | extra_skip);
    };
    box(u0, u1, v0, v0 + bar, 0);
    box(u0, u1, v1 - bar, v1, 0);
    const unsigned ends = (1u << (2 * ((axis + 2) % 3))) | (1u << (2 * ((axis + 2) % 3) + 1));
    box(u0, u0 + bar, v0 + bar, v1 - bar, ends);
    box(u1 - bar, u1, v0 + bar, v1 - bar, ends);
    // Blocks {a0, a1, b0, b1, colour} in [0, 1]^2 of the canvas, tiling it.
    const double cu0 = u0 + bar, cu1 = u1 - bar, cv0 = v0 + bar, cv1 = v1 - bar;
    for (const auto& k : blocks) {
      b.Rect(axis, positive, c + s * 0.015625, cu0 + (cu1 - cu0) * k[0], cu0 + (cu1 - cu0) * k[1],
             cv0 + (cv1 - cv0) * k[2], cv0 + (cv1 - cv0) * k[3],
             paint[static_cast<std::size_t>(k[4])]);
    }
  };
  // Above the sofa (wall x = 0: u = y, v = z): a Mondrian-like grid.
  picture(0, true, 0.0, 1.25, 1.875, 2.0, 3.0,
          {{0.0, 0.625, 0.0, 0.375, 0},
           {0.625, 1.0, 0.0, 0.375, 3},
           {0.0, 0.25, 0.375, 1.0, 3},
           {0.25, 1.0, 0.375, 0.75, 1},
           {0.25, 1.0, 0.75, 1.0, 2}});
  // Right of the window (wall z = 0: u = x, v = y): a landscape.
  picture(2, true, 0.0, 4.75, 5.625, 1.3125, 1.9375,
          {{0.0, 1.0, 0.0, 0.375, 5}, {0.0, 1.0, 0.375, 1.0, 4}});
  // Above the TV (wall x = 6, facing -x: u = y, v = z).
  picture(0, false, W, 1.5, 2.125, 2.25, 3.0,
          {{0.0, 0.5, 0.0, 0.5, 2},
           {0.5, 1.0, 0.0, 0.5, 1},
           {0.0, 0.5, 0.5, 1.0, 0},
           {0.5, 1.0, 0.5, 1.0, 3}});

  Scene scene = b.Take();
  Camera cam;
  cam.eye = Vec3(5.75, 1.625, 4.375);
  cam.look_at = Vec3(1.75, 0.875, 1.375);
  cam.up = Vec3(0.0, 1.0, 0.0);
  cam.vertical_fov_degrees = 60.0;
  cam.width = 800;
  cam.height = 600;
  scene.camera = cam;
  return scene;
}

std::string KnownNames() {
  std::string out;
  for (const std::string& n : BuiltinSceneNames()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<std::string> BuiltinSceneNames() { return {kLivingRoom}; }

namespace internal {

Scene ReadBuiltin(const std::string& name, const LoadOptions& options) {
  if (name != kLivingRoom) {
    throw Error(ErrorCode::kBadOption,
                "unknown built-in scene '" + name + "' (known: " + KnownNames() + ")");
  }
  Scene scene = LivingRoom("builtin:" + name);
  scene.source = "builtin:" + name;
  for (std::size_t k = 0; k < scene.faces.size(); ++k) {
    ValidateFace(scene.faces[k], k, options, scene.warnings);
  }
  return scene;
}

}  // namespace internal

Scene BuiltinScene(const std::string& name, const LoadOptions& options) {
  internal::CheckLoadOptions(options);
  Scene scene = internal::ReadBuiltin(name, options);
  ApplyMaterialOptions(scene, options);
  return scene;
}

}  // namespace nusselt::scene
