// verify/src/nef_check.cc — Nef_polyhedron_S2 reference for the boolean operations.
#include "nef_check.h"

#include <CGAL/Gmpq.h>
#include <CGAL/Gmpz.h>
#include <CGAL/Homogeneous.h>
#include <CGAL/Nef_polyhedron_S2.h>
#include <gmp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "nusselt/hemisphere/form_factor.h"

namespace nusselt::verify {

using Kernel = CGAL::Homogeneous<CGAL::Gmpz>;
using Nef = CGAL::Nef_polyhedron_S2<Kernel>;
using RT = CGAL::Gmpz;

struct NefRegion::Impl {
  Nef nef;
};

NefRegion::NefRegion() : impl_(std::make_shared<Impl>()) {}
NefRegion::NefRegion(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
NefRegion::~NefRegion() = default;
NefRegion::NefRegion(const NefRegion&) = default;
NefRegion& NefRegion::operator=(const NefRegion&) = default;

namespace {

using Int3 = std::array<RT, 3>;

// An integer vector with the direction of p - x, exactly (doubles are dyadic rationals; the
// common denominator is the largest power of two among them).
Int3 Direction(const Vec3& x, const Vec3& p) {
  CGAL::Gmpq q[3];
  RT den(1);
  for (int k = 0; k < 3; ++k) {
    q[k] = CGAL::Gmpq(p[k]) - CGAL::Gmpq(x[k]);
    if (q[k].denominator() > den) den = q[k].denominator();
  }
  Int3 out;
  for (int k = 0; k < 3; ++k) out[k] = q[k].numerator() * (den / q[k].denominator());
  return out;
}

Int3 Cross(const Int3& a, const Int3& b) {
  return Int3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Nef HalfSphere(const Int3& n) { return Nef(Nef::Sphere_circle(n[0], n[1], n[2])); }

// A convex polygon (counter-clockwise from outside: interior on the positive, "left" side of
// each edge circle) as the intersection of its edges' half-spheres.
Nef ConvexNef(const Vec3& x, const std::vector<Vec3>& piece) {
  std::vector<Int3> d;
  for (const Vec3& p : piece) d.push_back(Direction(x, p));
  Nef r(Nef::COMPLETE);
  for (std::size_t i = 0; i < d.size(); ++i) r = r * HalfSphere(Cross(d[i], d[(i + 1) % d.size()]));
  return r;
}

// Homogeneous integer coordinates to a double direction (scaled to avoid overflow).
Vec3 ToDirection(const RT& hx, const RT& hy, const RT& hz, const RT& hw) {
  long e[3];
  double m[3];
  const RT* c[3] = {&hx, &hy, &hz};
  long emax = std::numeric_limits<long>::min();
  for (int k = 0; k < 3; ++k) {
    m[k] = mpz_get_d_2exp(&e[k], c[k]->mpz());
    if (m[k] != 0.0) emax = std::max(emax, e[k]);
  }
  Vec3 v(0.0);
  for (int k = 0; k < 3; ++k) {
    if (m[k] != 0.0) v[k] = std::ldexp(m[k], static_cast<int>(e[k] - emax));
  }
  return CGAL::sign(hw) < 0 ? -v : v;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* BooleanOpName(hemisphere::BooleanOp op) {
  switch (op) {
    case hemisphere::BooleanOp::kIntersection:
      return "intersection";
    case hemisphere::BooleanOp::kDifference:
      return "difference";
    case hemisphere::BooleanOp::kUnion:
      return "union";
  }
  return "?";
}

NefRegion BuildNef(const ClipPair& pair, const ClipPolygon& p) {
  auto impl = std::make_shared<NefRegion::Impl>();
  Nef u(Nef::EMPTY);
  for (const std::vector<Vec3>& piece : p.pieces) u = u + ConvexNef(pair.x, piece);
  if (p.clip_to_horizon) u = u * HalfSphere(Direction(Vec3(0.0), pair.n));
  impl->nef = u.regularization();
  return NefRegion(std::move(impl));
}

NefRegion NefBoolean(const NefRegion& a, const NefRegion& b, hemisphere::BooleanOp op,
                     bool regularize) {
  auto impl = std::make_shared<NefRegion::Impl>();
  const Nef& na = a.impl().nef;
  const Nef& nb = b.impl().nef;
  switch (op) {
    case hemisphere::BooleanOp::kIntersection:
      impl->nef = na * nb;
      break;
    case hemisphere::BooleanOp::kDifference:
      impl->nef = na - nb;
      break;
    case hemisphere::BooleanOp::kUnion:
      impl->nef = na + nb;
      break;
  }
  if (regularize) impl->nef = impl->nef.regularization();
  return NefRegion(std::move(impl));
}

RegionSummary Summarize(const NefRegion& r, const Vec3& n) {
  RegionSummary s;
  const Nef& nef = r.impl().nef;
  std::vector<Vec3> d;
  Nef::SFace_const_iterator f;
  CGAL_forall_sfaces(f, nef) {
    if (!f->mark()) continue;
    ++s.pieces;
    int cycles = 0;
    Nef::SFace_cycle_const_iterator c;
    CGAL_forall_sface_cycles_of(c, f) {
      d.clear();
      if (c.is_shalfedge()) {
        // The face lies to the left of its cycles (counter-clockwise from outside, as ours).
        // An edge runs from its source to its target counter-clockwise about its circle's
        // normal, and can be half a great circle or longer (a wall seen from 1e-6 spans nearly
        // pi; the minor arc between its end points then turned the cycle's area by 2 pi): edges
        // of pi / 2 or more get points along their own arc, so that every step is a minor arc.
        Nef::SHalfedge_const_handle e(c), e0(c);
        do {
          const Nef::Sphere_point& ps = e->source()->point();
          const Nef::Sphere_point& pt = e->snext()->source()->point();
          const Nef::Sphere_circle& k = e->circle();
          const Vec3 p = glm::normalize(ToDirection(ps.hx(), ps.hy(), ps.hz(), ps.hw()));
          const Vec3 q = glm::normalize(ToDirection(pt.hx(), pt.hy(), pt.hz(), pt.hw()));
          const Vec3 nc = glm::normalize(ToDirection(k.a(), k.b(), k.c(), RT(1)));
          d.push_back(p);
          // The turn from p to q about the circle: its sign (which way round) exactly, from the
          // homogeneous coordinates; its size in double.
          const RT det = k.a() * (ps.hy() * pt.hz() - ps.hz() * pt.hy()) +
                         k.b() * (ps.hz() * pt.hx() - ps.hx() * pt.hz()) +
                         k.c() * (ps.hx() * pt.hy() - ps.hy() * pt.hx());
          const RT dot = ps.hx() * pt.hx() + ps.hy() * pt.hy() + ps.hz() * pt.hz();
          const int w = CGAL::sign(ps.hw()) * CGAL::sign(pt.hw());
          const int turn = CGAL::sign(det) * w, along = CGAL::sign(dot) * w;
          const double size = std::atan2(glm::length(glm::cross(p, q)), glm::dot(p, q));
          double angle = 0.0;
          if (turn > 0) {
            angle = size;
          } else if (turn < 0) {
            angle = 2.0 * std::numbers::pi - size;
          } else {
            angle = along < 0 ? std::numbers::pi : (e->snext() == e ? 2.0 * std::numbers::pi : 0.0);
          }
          const Vec3 side = glm::cross(nc, p);
          const int steps = static_cast<int>(std::ceil(angle / (0.5 * std::numbers::pi)));
          for (int i = 1; i < steps; ++i) {
            const double a = angle * i / steps;
            d.push_back(std::cos(a) * p + std::sin(a) * side);
          }
          e = e->snext();
        } while (e != e0);
      } else if (c.is_shalfloop()) {
        // A whole great circle: four points along it in its direction n_c x d.
        Nef::SHalfloop_const_handle l(c);
        const Nef::Sphere_circle& k = l->circle();
        const Vec3 nc = ToDirection(k.a(), k.b(), k.c(), RT(1));
        const Vec3 t = std::fabs(nc.x) < std::fabs(nc.z) ? Vec3(1, 0, 0) : Vec3(0, 0, 1);
        Vec3 d0(nc.y * t.z - nc.z * t.y, nc.z * t.x - nc.x * t.z, nc.x * t.y - nc.y * t.x);
        const Vec3 d1(nc.y * d0.z - nc.z * d0.y, nc.z * d0.x - nc.x * d0.z,
                      nc.x * d0.y - nc.y * d0.x);
        const double l0 = std::sqrt(d0.x * d0.x + d0.y * d0.y + d0.z * d0.z);
        const double l1 = std::sqrt(d1.x * d1.x + d1.y * d1.y + d1.z * d1.z);
        d = {d0 / l0, d1 / l1, -d0 / l0, -d1 / l1};
      } else {
        continue;  // an isolated vertex (none after regularisation)
      }
      ++cycles;
      s.area += hemisphere::SolidAngle(std::span<const Vec3>(d), n);
    }
    s.holes += cycles > 0 ? cycles - 1 : 0;
  }
  return s;
}

std::size_t NefComplexity(const NefRegion& r) {
  const Nef& nef = r.impl().nef;
  return nef.number_of_svertices() + nef.number_of_sedges() + nef.number_of_sloops();
}

std::size_t NefMaxCoordinateBits(const NefRegion& r) {
  const Nef& nef = r.impl().nef;
  std::size_t bits = 0;
  Nef::SVertex_const_iterator v;
  CGAL_forall_svertices(v, nef) {
    const Nef::Sphere_point& p = v->point();
    for (const RT* c : {&p.hx(), &p.hy(), &p.hz(), &p.hw()}) {
      bits = std::max(bits, static_cast<std::size_t>(mpz_sizeinbase(c->mpz(), 2)));
    }
  }
  return bits;
}

hemisphere::Region BuildOurs(const ClipPair& pair, const ClipPolygon& p) {
  hemisphere::Region r = hemisphere::RegionFromPoints(p.boundary);
  if (p.clip_to_horizon) {
    r = hemisphere::Intersection(pair.x, r, hemisphere::HemisphereRegion(pair.n));
  }
  return r;
}

RegionSummary Summarize(const Vec3& x, const hemisphere::Region& r, const Vec3& n) {
  const hemisphere::RegionTopology t = hemisphere::Topology(x, r, n);
  RegionSummary s;
  s.pieces = t.pieces;
  s.holes = t.holes;
  s.area = hemisphere::SolidAngle(x, r, n);
  return s;
}

ClipCheck CheckAgainstNef(const ClipPair& pair) {
  using hemisphere::BooleanOp;
  constexpr BooleanOp kOps[3] = {BooleanOp::kIntersection, BooleanOp::kDifference,
                                 BooleanOp::kUnion};
  ClipCheck check;
  try {
    const hemisphere::Region a = BuildOurs(pair, pair.a);
    const hemisphere::Region b = BuildOurs(pair, pair.b);
    std::string why;
    if (!hemisphere::IsValid(pair.x, a, &why, &pair.n) ||
        !hemisphere::IsValid(pair.x, b, &why, &pair.n)) {
      check.inputs_valid = false;
      check.error = "generated input is not a valid region: " + why;
      return check;
    }
    hemisphere::Region out[3];
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 3; ++i) out[i] = hemisphere::Boolean(pair.x, a, b, kOps[i]);
    check.ours_seconds = Seconds(t0);
    for (int i = 0; i < 3; ++i) {
      OpCheck& oc = check.op[i];
      oc.ours = Summarize(pair.x, out[i], pair.n);
      oc.ours_valid = hemisphere::IsValid(pair.x, out[i], &oc.invalid_reason, &pair.n);
    }
  } catch (const std::exception& e) {
    check.error = std::string("ours: ") + e.what();
    return check;
  }
  try {
    const NefRegion na = BuildNef(pair, pair.a);
    const NefRegion nb = BuildNef(pair, pair.b);
    NefRegion out[3];
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 3; ++i) out[i] = NefBoolean(na, nb, kOps[i]);
    check.nef_seconds = Seconds(t0);
    for (int i = 0; i < 3; ++i) check.op[i].nef = Summarize(out[i], pair.n);
  } catch (const std::exception& e) {
    check.error = std::string("Nef_polyhedron_S2: ") + e.what();
  }
  return check;
}

}  // namespace nusselt::verify
