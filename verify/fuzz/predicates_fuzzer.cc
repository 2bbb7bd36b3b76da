// verify/fuzz/predicates_fuzzer.cc — libFuzzer harness for the robust predicates.
//
// Input: a stream of doubles (8 bytes each, little endian; a short tail is zero-padded), plus one
// selector byte that chooses how the doubles are reused, so that the fuzzer can reach repeated
// points, shared endpoints and exact zeros without having to guess 8-byte patterns twice.
// Checks, for every input: no crash or sanitizer report; non-finite input throws nusselt::Error
// (never a sign); each public predicate agrees with an exact rational evaluation of its
// textbook formula (GMP mpq, independent of the library's stages) and with the algebraic
// properties documented in predicates.h. Any violation aborts (a crash for libFuzzer).
#include <gmpxx.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <vector>

#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"

namespace {

using nusselt::robust::GreatCircle;
using nusselt::robust::Sign;
using nusselt::robust::Vec3;

struct Q3 {
  mpq_class x, y, z;
};
Q3 Q(const Vec3& v) { return {mpq_class(v.x), mpq_class(v.y), mpq_class(v.z)}; }
Q3 Sub(const Q3& a, const Q3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Q3 Cross(const Q3& a, const Q3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
mpq_class Dot(const Q3& a, const Q3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Sign S(const mpq_class& v) { return static_cast<Sign>(sgn(v)); }
Q3 Normal(const Vec3& x, const GreatCircle& c) {
  if (c.is_plane()) return Q(c.n());
  return Cross(Sub(Q(c.a()), Q(x)), Sub(Q(c.b()), Q(x)));
}

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "predicates_fuzzer: %s\n", what);
  std::abort();
}
void Expect(bool ok, const char* what) {
  if (!ok) Fail(what);
}

using nusselt::robust::IsFinite;

// Calls f; returns false if it threw nusselt::Error (required iff some input is non-finite).
template <class F>
bool Try(bool all_finite, F f) {
  try {
    f();
  } catch (const nusselt::Error& e) {
    if (all_finite && e.code() == nusselt::ErrorCode::kNonFiniteInput)
      Fail("finite input rejected");
    if (!all_finite && e.code() != nusselt::ErrorCode::kNonFiniteInput &&
        e.code() != nusselt::ErrorCode::kPrecondition) {
      Fail("non-finite input: wrong error code");
    }
    return false;
  }
  if (!all_finite) Fail("non-finite input accepted");
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t selector = data[0];
  ++data, --size;
  std::vector<double> v(21, 0.0);
  for (std::size_t i = 0; i < v.size() && i * 8 < size; ++i) {
    std::uint8_t b[8] = {};
    std::memcpy(b, data + i * 8, std::min<std::size_t>(8, size - i * 8));
    std::memcpy(&v[i], b, 8);
  }
  Vec3 p[7];
  for (int i = 0; i < 7; ++i) p[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  // Reuse: low bits repeat points (shared endpoints), bit 3/4 make planes of circles 2/3.
  if (selector & 1) p[3] = p[1];
  if (selector & 2) p[5] = p[2];
  if (selector & 4) p[6] = p[0] + (p[1] - p[0]) * 0.5;  // rounded: nearly or exactly coplanar
  const Vec3 &x = p[0], &a = p[1], &b = p[2], &c = p[3];
  // Finiteness of the inputs each predicate actually reads.
  const auto all = [](std::initializer_list<Vec3> vs) {
    bool ok = true;
    for (const Vec3& q : vs) ok = ok && IsFinite(q);
    return ok;
  };

  // Orient and its properties.
  Try(all({x, a, b, c}), [&] {
    const Sign s = nusselt::robust::Orient(x, a, b, c);
    Expect(s == S(Dot(Cross(Sub(Q(a), Q(x)), Sub(Q(b), Q(x))), Sub(Q(c), Q(x)))), "Orient sign");
    Expect(nusselt::robust::Orient(x, b, a, c) == -s, "Orient antisymmetry");
    Expect(nusselt::robust::Orient(x, b, c, a) == s, "Orient cyclic");
  });
  // PlaneSide.
  Try(all({x, p[4], c}), [&] {
    const Sign s = nusselt::robust::PlaneSide(x, p[4], c);
    Expect(s == S(Dot(Q(p[4]), Sub(Q(c), Q(x)))), "PlaneSide sign");
    Expect(nusselt::robust::PlaneSide(x, -p[4], c) == -s, "PlaneSide negation");
  });
  // ImplicitSide with edges and planes.
  const GreatCircle c1 = GreatCircle::Edge(a, b);
  const GreatCircle c2 = (selector & 8) ? GreatCircle::Plane(p[4]) : GreatCircle::Edge(c, p[4]);
  const GreatCircle c3 = (selector & 16) ? GreatCircle::Plane(p[6]) : GreatCircle::Edge(p[5], p[6]);
  const bool circles_finite = all({x, a, b, p[4], p[6]}) && ((selector & 8) || IsFinite(c)) &&
                              ((selector & 16) || IsFinite(p[5]));
  Try(circles_finite, [&] {
    const Sign s = nusselt::robust::ImplicitSide(x, c1, c2, c3);
    Expect(s == S(Dot(Cross(Normal(x, c1), Normal(x, c2)), Normal(x, c3))), "ImplicitSide sign");
    Expect(nusselt::robust::ImplicitSide(x, c2, c1, c3) == -s, "ImplicitSide antisymmetry");
    Expect(nusselt::robust::ImplicitSide(x, c3, c1, c2) == s, "ImplicitSide cyclic");
  });
  // CompareAlongArc: precondition errors are allowed, signs must match the rationals.
  try {
    const Sign s = nusselt::robust::CompareAlongArc(x, a, b, c2, c3);
    Expect(circles_finite, "CompareAlongArc accepted non-finite input");
    const Q3 qa = Sub(Q(a), Q(x)), qb = Sub(Q(b), Q(x));
    const Q3 n1 = Normal(x, c2), n2 = Normal(x, c3);
    const mpq_class t1 = Dot(n1, qa) / (Dot(n1, qa) - Dot(n1, qb));
    const mpq_class t2 = Dot(n2, qa) / (Dot(n2, qa) - Dot(n2, qb));
    Expect(s == S(t1 - t2), "CompareAlongArc order");
  } catch (const nusselt::Error& e) {
    if (circles_finite) {
      Expect(e.code() == nusselt::ErrorCode::kPrecondition, "CompareAlongArc: unexpected error");
      const Q3 qa = Sub(Q(a), Q(x)), qb = Sub(Q(b), Q(x));
      const Q3 n1 = Normal(x, c2), n2 = Normal(x, c3);
      const bool bad1 = S(Dot(n1, qa)) == S(Dot(n1, qb));
      const bool bad2 = S(Dot(n2, qa)) == S(Dot(n2, qb));
      Expect(bad1 || bad2, "CompareAlongArc: precondition error on a valid input");
    }
  }
  return 0;
}
