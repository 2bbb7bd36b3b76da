// Downstream smoke test: uses the installed nusselt::robust through its public headers only and
// checks the exact sign of a few predicates whose answer is known by hand, and links
// nusselt::scene (whose OBJ reader needs tinyobjloader, found by the package config). Exit
// status 1 on any wrong answer.
#include <cmath>
#include <cstdio>
#include <limits>

#include <nusselt/robust/error.h>
#include <nusselt/robust/predicates.h>
#include <nusselt/robust/sign.h>
#include <nusselt/robust/stats.h>
#include <nusselt/scene/load.h>

namespace {

using nusselt::robust::GreatCircle;
using nusselt::robust::Sign;
using nusselt::robust::Vec3;

int failures = 0;
int checks = 0;

void Expect(const char* what, Sign got, Sign want) {
  ++checks;
  if (got != want) {
    ++failures;
    std::printf("FAIL %s: got %s, want %s\n", what, nusselt::robust::SignName(got),
                nusselt::robust::SignName(want));
  }
}

}  // namespace

int main() {
  namespace nr = nusselt::robust;
  nr::ResetThreadPredicateStats();

  // Orient: the unit tetrahedron, right-handed.
  const Vec3 o(0.0), e1(1, 0, 0), e2(0, 1, 0), e3(0, 0, 1);
  Expect("Orient(o, e1, e2, e3)", nr::Orient(o, e1, e2, e3), Sign::Positive);
  Expect("Orient(o, e1, e2, -e3)", nr::Orient(o, e1, e2, -e3), Sign::Negative);
  Expect("Orient(o, e2, e1, e3)", nr::Orient(o, e2, e1, e3), Sign::Negative);
  Expect("Orient(o, e1, e2, e1+e2)", nr::Orient(o, e1, e2, e1 + e2), Sign::Zero);
  Expect("Orient(o, e1, e1, e3)", nr::Orient(o, e1, e1, e3), Sign::Zero);

  // Orient on dyadic points: c = x + 3 (a - x) - 5 (b - x) lies exactly on the plane through
  // x, a, b (normal (1,2,3) x (3,-1,2) = (7,7,-7)); one ulp up in z puts it on the negative side.
  const Vec3 x(0.5, 0.25, 0.125);
  const Vec3 a = x + Vec3(1, 2, 3) * 0.125;
  const Vec3 b = x + Vec3(3, -1, 2) * 0.125;
  const Vec3 c = x + (a - x) * 3.0 - (b - x) * 5.0;
  Vec3 c_up = c;
  c_up.z = std::nextafter(c.z, 1e300);
  Vec3 c_down = c;
  c_down.z = std::nextafter(c.z, -1e300);
  Expect("Orient(x, a, b, c) coplanar", nr::Orient(x, a, b, c), Sign::Zero);
  Expect("Orient(x, a, b, c + ulp z)", nr::Orient(x, a, b, c_up), Sign::Negative);
  Expect("Orient(x, a, b, c - ulp z)", nr::Orient(x, a, b, c_down), Sign::Positive);

  // PlaneSide (horizon test).
  Expect("PlaneSide above", nr::PlaneSide(o, e3, Vec3(5, 5, 1e-300)), Sign::Positive);
  Expect("PlaneSide on", nr::PlaneSide(o, e3, Vec3(5, 5, 0)), Sign::Zero);
  Expect("PlaneSide tilted on", nr::PlaneSide(o, Vec3(1, 1, 0), Vec3(1, -1, 7)), Sign::Zero);
  Expect("PlaneSide below", nr::PlaneSide(x, e3, Vec3(x.x, x.y, std::nextafter(x.z, 0.0))),
         Sign::Negative);

  // ImplicitSide: horizon z = 0 meets the plane x = 0 in e3 x e1 = e2.
  const GreatCircle horizon = GreatCircle::Plane(e3);
  const GreatCircle yz = GreatCircle::Plane(e1);
  Expect("ImplicitSide vs Edge(e1, e3)",
         nr::ImplicitSide(o, horizon, yz, GreatCircle::Edge(e1, e3)), Sign::Negative);
  Expect("ImplicitSide vs Edge(e3, e1)",
         nr::ImplicitSide(o, horizon, yz, GreatCircle::Edge(e3, e1)), Sign::Positive);
  Expect("ImplicitSide vs Edge(e2, e3)",
         nr::ImplicitSide(o, horizon, yz, GreatCircle::Edge(e2, e3)), Sign::Zero);

  // CompareAlongArc on the arc e1 -> e2: Plane(1,-1,0) crosses at t = 1/2, Plane(1,-3,0) at 1/4.
  const GreatCircle half = GreatCircle::Plane(Vec3(1, -1, 0));
  const GreatCircle quarter = GreatCircle::Plane(Vec3(1, -3, 0));
  Expect("CompareAlongArc(half, quarter)", nr::CompareAlongArc(o, e1, e2, half, quarter),
         Sign::Positive);
  Expect("CompareAlongArc(quarter, half)", nr::CompareAlongArc(o, e1, e2, quarter, half),
         Sign::Negative);
  Expect("CompareAlongArc(half, half)", nr::CompareAlongArc(o, e1, e2, half, half), Sign::Zero);

  // Non-finite input is rejected with nusselt::Error, never answered with a sign.
  ++checks;
  try {
    const Vec3 bad(std::numeric_limits<double>::quiet_NaN(), 0, 0);
    nr::Orient(o, e1, e2, bad);
    ++failures;
    std::printf("FAIL Orient with NaN did not throw\n");
  } catch (const nusselt::Error& e) {
    if (e.code() != nusselt::ErrorCode::kNonFiniteInput) {
      ++failures;
      std::printf("FAIL Orient with NaN threw code %s\n", nusselt::ErrorCodeName(e.code()));
    }
  }

  // The counters saw the calls.
  ++checks;
  const nr::PredicateStats stats = nr::ThreadPredicateStats();
  if (stats.orient.total() < 8) {
    ++failures;
    std::printf("FAIL orient counters: %llu calls counted, want >= 8\n",
                static_cast<unsigned long long>(stats.orient.total()));
  }

  // The scene layer: an unknown built-in scene is a bad option, a missing OBJ a bad file.
  for (const char* source : {"builtin:no-such-scene", "no-such-scene.obj"}) {
    ++checks;
    const nusselt::ErrorCode want =
        source[0] == 'b' ? nusselt::ErrorCode::kBadOption : nusselt::ErrorCode::kBadFile;
    try {
      nusselt::scene::LoadScene(source);
      ++failures;
      std::printf("FAIL LoadScene(%s) did not throw\n", source);
    } catch (const nusselt::Error& e) {
      if (e.code() != want) {
        ++failures;
        std::printf("FAIL LoadScene(%s) threw code %s\n", source, nusselt::ErrorCodeName(e.code()));
      }
    }
  }

  std::printf("downstream: %d of %d checks passed\n", checks - failures, checks);
  return failures == 0 ? 0 : 1;
}
