// verify/src/fuzz_generate.h — the case generators of the `nusselt-verify fuzz` classes.
//
// Each is deterministic in (seed, index) (rng.h) and returns a valid case: finite coordinates,
// faces of at least three vertices that are simple polygons. The degenerate configurations are
// exact: points lie on small dyadic grids (multiples of 2^-4 in frames of small integer vectors),
// so coplanarity, shared edges, points on rays through x and on the horizon hold exactly in
// doubles; only class `near` moves them off by ulps or scales them to extreme magnitudes.
//
//   coplanar          patches in one plane — overlapping, sharing edges, nested — seen from a
//                     point in that plane or off it; parallel rectangles (see FuzzCase);
//   touching          T-junctions, roofs (shared edges at an angle, shared vertices), a vertex on
//                     another polygon's edge or face, walls standing on or crossing the horizon,
//                     edges and vertices on the same rays from x, parallel rectangles whose
//                     occluders share edges and whose shadows end exactly on the emitter's edges;
//   interpenetrating  an edge piercing a polygon, two polygons crossing along a segment,
//                     boxes and parallelepipeds through each other, cyclic overlaps (a pinwheel
//                     of four planks, each over the next);
//   near              a case of the classes above (or a room) perturbed by a few ulps, scaled by
//                     2^k (|k| <= 660, about 1e-200 .. 1e200, exact), with tiny polygons moved
//                     far away or polygons made huge close to x;
//   scene             a closed room (walls subdivided with T-junctions) with furniture — boxes,
//                     tables, plates, rugs on the floor, boxes through walls and each other — and
//                     x strictly inside, sometimes 1e-6 from a wall with n nearly parallel to it,
//                     or on a piece of furniture.
#pragma once

#include <cstdint>

#include "fuzz_case.h"

namespace nusselt::verify {

FuzzCase GenerateCoplanar(std::uint64_t seed, std::uint64_t index);
FuzzCase GenerateTouching(std::uint64_t seed, std::uint64_t index);
FuzzCase GenerateInterpenetrating(std::uint64_t seed, std::uint64_t index);
FuzzCase GenerateNear(std::uint64_t seed, std::uint64_t index);
FuzzCase GenerateScene(std::uint64_t seed, std::uint64_t index);
// The rooms of GenerateScene, unperturbed (the bounds check builds an octree on them).
FuzzCase GenerateBounds(std::uint64_t seed, std::uint64_t index);

}  // namespace nusselt::verify
