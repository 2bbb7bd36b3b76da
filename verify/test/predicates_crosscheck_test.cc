// verify/test/predicates_crosscheck_test.cc — robust/ against the exact CGAL reference.
//
// For each input class R, D, Z, X (cases.h) and each predicate: the public predicate, the triage
// stage, the exact stage and each exact sub-stage agree with the textbook formula evaluated in
// exact rationals (reference.h); the triage error bound holds on every case and is not absurdly
// loose; non-finite input is rejected; the stage counters add up to the number of calls.
// A failure prints the case as hex floats with its (class, seed, index).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cases.h"
#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"
#include "nusselt/robust/stats.h"
#include "reference.h"
#include "stages.h"

namespace nusselt::verify {
namespace {

namespace ri = robust::internal;
using robust::Sign;

constexpr std::size_t kCases = 20000;
constexpr std::uint64_t kSeed = 20251212;
constexpr int kMaxReported = 5;  // failing cases printed per test

// Generated cases of one class with their reference answers, computed on first use (ctest runs
// every test in its own process, so each test only pays for the predicate it checks).
class ClassData {
 public:
  explicit ClassData(InputClass c) : c_(c) {}

  const std::vector<OrientCase>& orient() {
    return Load(orient_, orient_ref_, GenerateOrientCases, ReferenceOrient).first;
  }
  const std::vector<Sign>& orient_ref() {
    return Load(orient_, orient_ref_, GenerateOrientCases, ReferenceOrient).second;
  }
  const std::vector<PlaneSideCase>& plane_side() {
    return Load(plane_side_, plane_side_ref_, GeneratePlaneSideCases, ReferencePlaneSide).first;
  }
  const std::vector<Sign>& plane_side_ref() {
    return Load(plane_side_, plane_side_ref_, GeneratePlaneSideCases, ReferencePlaneSide).second;
  }
  const std::vector<ImplicitSideCase>& implicit_side() {
    return Load(implicit_side_, implicit_side_ref_, GenerateImplicitSideCases,
                ReferenceImplicitSide)
        .first;
  }
  const std::vector<Sign>& implicit_side_ref() {
    return Load(implicit_side_, implicit_side_ref_, GenerateImplicitSideCases,
                ReferenceImplicitSide)
        .second;
  }
  const std::vector<CompareAlongArcCase>& compare() {
    return Load(compare_, compare_ref_, GenerateCompareAlongArcCases, ReferenceCompareAlongArc)
        .first;
  }
  const std::vector<CompareAlongArcReference>& compare_ref() {
    return Load(compare_, compare_ref_, GenerateCompareAlongArcCases, ReferenceCompareAlongArc)
        .second;
  }

 private:
  template <class Case, class Ref, class Gen, class Eval>
  std::pair<const std::vector<Case>&, const std::vector<Ref>&> Load(std::vector<Case>& cases,
                                                                    std::vector<Ref>& refs, Gen gen,
                                                                    Eval eval) {
    if (cases.empty()) {
      cases = gen(c_, kSeed, kCases);
      refs.reserve(cases.size());
      for (const Case& k : cases) refs.push_back(eval(k));
    }
    return {cases, refs};
  }

  InputClass c_;
  std::vector<OrientCase> orient_;
  std::vector<Sign> orient_ref_;
  std::vector<PlaneSideCase> plane_side_;
  std::vector<Sign> plane_side_ref_;
  std::vector<ImplicitSideCase> implicit_side_;
  std::vector<Sign> implicit_side_ref_;
  std::vector<CompareAlongArcCase> compare_;
  std::vector<CompareAlongArcReference> compare_ref_;
};

ClassData& Data(InputClass c) {
  static std::array<ClassData, 4> cache = {
      ClassData(InputClass::kRandom), ClassData(InputClass::kNearDegenerate),
      ClassData(InputClass::kExactDegenerate), ClassData(InputClass::kExtreme)};
  return cache[static_cast<std::size_t>(c)];
}

// Counts failures and reports the first few with their reproducer.
class Failures {
 public:
  explicit Failures(InputClass c) : class_(c) {}
  template <class Case>
  void Add(const char* what, std::size_t index, const Case& k, const std::string& detail) {
    if (count_++ < kMaxReported) {
      ADD_FAILURE() << what << " class " << InputClassName(class_) << " seed " << kSeed << " index "
                    << index << ": " << detail << "\n"
                    << Describe(k);
    }
  }
  int count() const { return count_; }

 private:
  InputClass class_;
  int count_ = 0;
};

std::string Got(Sign ours, Sign ref) {
  return std::string("ours ") + robust::SignName(ours) + ", reference " + robust::SignName(ref);
}

class CrossCheck : public ::testing::TestWithParam<InputClass> {};

// ---- Public predicates. ----

TEST_P(CrossCheck, Orient) {
  ClassData& d = Data(GetParam());
  Failures f(GetParam());
  for (std::size_t i = 0; i < d.orient().size(); ++i) {
    const OrientCase& k = d.orient()[i];
    const Sign s = robust::Orient(k.x, k.a, k.b, k.c);
    if (s != d.orient_ref()[i]) f.Add("Orient", i, k, Got(s, d.orient_ref()[i]));
  }
  EXPECT_EQ(f.count(), 0);
}

TEST_P(CrossCheck, PlaneSide) {
  ClassData& d = Data(GetParam());
  Failures f(GetParam());
  for (std::size_t i = 0; i < d.plane_side().size(); ++i) {
    const PlaneSideCase& k = d.plane_side()[i];
    const Sign s = robust::PlaneSide(k.x, k.n, k.v);
    if (s != d.plane_side_ref()[i]) f.Add("PlaneSide", i, k, Got(s, d.plane_side_ref()[i]));
  }
  EXPECT_EQ(f.count(), 0);
}

// CircleSide on edge circles (the Orient cases) and plane circles (the PlaneSide cases), against
// the reference's own evaluation of n_c . (v - x).
TEST_P(CrossCheck, CircleSide) {
  ClassData& d = Data(GetParam());
  Failures f(GetParam());
  for (std::size_t i = 0; i < d.orient().size(); i += 4) {
    const OrientCase& k = d.orient()[i];
    const GreatCircle c = GreatCircle::Edge(k.a, k.b);
    const Sign s = robust::CircleSide(k.x, c, k.c);
    const Sign ref = ReferenceCircleSide(k.x, c, k.c);
    if (s != ref) f.Add("CircleSide(edge)", i, k, Got(s, ref));
    if (ref != d.orient_ref()[i])
      f.Add("reference CircleSide != Orient", i, k, Got(ref, d.orient_ref()[i]));
  }
  for (std::size_t i = 0; i < d.plane_side().size(); i += 4) {
    const PlaneSideCase& k = d.plane_side()[i];
    const GreatCircle c = GreatCircle::Plane(k.n);
    const Sign s = robust::CircleSide(k.x, c, k.v);
    const Sign ref = ReferenceCircleSide(k.x, c, k.v);
    if (s != ref) f.Add("CircleSide(plane)", i, k, Got(s, ref));
  }
  EXPECT_EQ(f.count(), 0);
}

TEST_P(CrossCheck, ImplicitSide) {
  ClassData& d = Data(GetParam());
  Failures f(GetParam());
  for (std::size_t i = 0; i < d.implicit_side().size(); ++i) {
    const ImplicitSideCase& k = d.implicit_side()[i];
    const Sign s = robust::ImplicitSide(k.x, k.c1, k.c2, k.c3);
    if (s != d.implicit_side_ref()[i])
      f.Add("ImplicitSide", i, k, Got(s, d.implicit_side_ref()[i]));
  }
  EXPECT_EQ(f.count(), 0);
}

TEST_P(CrossCheck, CompareAlongArc) {
  ClassData& d = Data(GetParam());
  Failures f(GetParam());
  for (std::size_t i = 0; i < d.compare().size(); ++i) {
    const CompareAlongArcCase& k = d.compare()[i];
    const CompareAlongArcReference& ref = d.compare_ref()[i];
    try {
      const Sign s = robust::CompareAlongArc(k.x, k.a, k.b, k.d1, k.d2);
      if (!ref.precondition_holds) {
        f.Add("CompareAlongArc", i, k,
              std::string("ours ") + robust::SignName(s) + ", reference: precondition fails");
      } else if (s != ref.sign) {
        f.Add("CompareAlongArc", i, k, Got(s, ref.sign));
      }
    } catch (const Error& e) {
      if (ref.precondition_holds || e.code() != ErrorCode::kPrecondition) {
        f.Add("CompareAlongArc", i, k,
              std::string("threw ") + ErrorCodeName(e.code()) + " (" + e.what() + "), reference " +
                  (ref.precondition_holds ? robust::SignName(ref.sign) : "precondition fails"));
      }
    }
  }
  EXPECT_EQ(f.count(), 0);
}

// ---- Triage stages: never wrong when certain, never Zero. ----

template <class Case, class Ref>
void CheckTriage(const char* what, InputClass c, const std::vector<Case>& cases,
                 const std::vector<Ref>& refs, auto triage, std::size_t& certain) {
  Failures f(c);
  certain = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::optional<Sign> t = triage(cases[i]);
    if (!t) continue;
    ++certain;
    if (*t == Sign::Zero) f.Add(what, i, cases[i], "triage returned Zero");
    if (*t != refs[i]) f.Add(what, i, cases[i], Got(*t, refs[i]));
  }
  EXPECT_EQ(f.count(), 0);
}

TEST_P(CrossCheck, TriageIsNeverWrong) {
  const InputClass c = GetParam();
  ClassData& d = Data(c);
  std::size_t n_orient = 0, n_plane = 0, n_implicit = 0;
  CheckTriage(
      "OrientTriage", c, d.orient(), d.orient_ref(),
      [](const OrientCase& k) { return ri::OrientTriage(k.x, k.a, k.b, k.c); }, n_orient);
  CheckTriage(
      "PlaneSideTriage", c, d.plane_side(), d.plane_side_ref(),
      [](const PlaneSideCase& k) { return ri::PlaneSideTriage(k.x, k.n, k.v); }, n_plane);
  CheckTriage(
      "ImplicitSideTriage", c, d.implicit_side(), d.implicit_side_ref(),
      [](const ImplicitSideCase& k) { return ri::ImplicitSideTriage(k.x, k.c1, k.c2, k.c3); },
      n_implicit);
  // The triage value and bound: |value| > bound must imply the reference sign.
  Failures f(c);
  for (std::size_t i = 0; i < d.orient().size(); ++i) {
    const OrientCase& k = d.orient()[i];
    const ri::TriageValue t = ri::OrientTriageValue(k.x, k.a, k.b, k.c);
    if (std::fabs(t.value) > t.bound &&
        (t.value > 0 ? Sign::Positive : Sign::Negative) != d.orient_ref()[i]) {
      f.Add("OrientTriageValue", i, k, "certain but wrong");
    }
  }
  for (std::size_t i = 0; i < d.plane_side().size(); ++i) {
    const PlaneSideCase& k = d.plane_side()[i];
    const ri::TriageValue t = ri::PlaneSideTriageValue(k.x, k.n, k.v);
    if (std::fabs(t.value) > t.bound &&
        (t.value > 0 ? Sign::Positive : Sign::Negative) != d.plane_side_ref()[i]) {
      f.Add("PlaneSideTriageValue", i, k, "certain but wrong");
    }
  }
  for (std::size_t i = 0; i < d.implicit_side().size(); ++i) {
    const ImplicitSideCase& k = d.implicit_side()[i];
    const ri::TriageValue t = ri::ImplicitSideTriageValue(k.x, k.c1, k.c2, k.c3);
    if (std::fabs(t.value) > t.bound &&
        (t.value > 0 ? Sign::Positive : Sign::Negative) != d.implicit_side_ref()[i]) {
      f.Add("ImplicitSideTriageValue", i, k, "certain but wrong");
    }
  }
  EXPECT_EQ(f.count(), 0);
  std::cout << "[ triage   ] class " << InputClassName(c) << ": certain on " << n_orient
            << " orient, " << n_plane << " plane_side, " << n_implicit << " implicit_side of "
            << kCases << " cases each\n";
}

// ---- Triage error bounds: |exact - value| <= bound on every case, and not absurdly loose. ----

struct BoundStats {
  int violations = 0;
  double max_error_over_bound = 0.0;  // the tightest case: 1 would be a sharp bound
  std::size_t finite_bounds = 0;
};

template <class Case>
BoundStats CheckBounds(const char* what, InputClass c, const std::vector<Case>& cases,
                       auto triage_value, auto check) {
  Failures f(c);
  BoundStats s;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const ri::TriageValue t = triage_value(cases[i]);
    if (!std::isnan(t.bound) && std::isfinite(t.bound)) ++s.finite_bounds;
    const ErrorBoundCheck e = check(cases[i], t.value, t.bound);
    // A NaN bound claims nothing (the triage is then never certain): only finite values count.
    if (std::isnan(t.bound)) continue;
    if (!e.holds) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "error bound violated: value " << t.value << " bound " << t.bound << " exact "
          << e.exact << " |error| " << e.error;
      f.Add(what, i, cases[i], msg.str());
    }
    if (std::isfinite(t.bound))
      s.max_error_over_bound = std::max(s.max_error_over_bound, e.error_over_bound);
  }
  s.violations = f.count();
  return s;
}

TEST_P(CrossCheck, TriageErrorBoundHolds) {
  const InputClass c = GetParam();
  ClassData& d = Data(c);
  const BoundStats o = CheckBounds(
      "OrientTriageValue", c, d.orient(),
      [](const OrientCase& k) { return ri::OrientTriageValue(k.x, k.a, k.b, k.c); },
      CheckOrientErrorBound);
  const BoundStats p = CheckBounds(
      "PlaneSideTriageValue", c, d.plane_side(),
      [](const PlaneSideCase& k) { return ri::PlaneSideTriageValue(k.x, k.n, k.v); },
      CheckPlaneSideErrorBound);
  const BoundStats q = CheckBounds(
      "ImplicitSideTriageValue", c, d.implicit_side(),
      [](const ImplicitSideCase& k) { return ri::ImplicitSideTriageValue(k.x, k.c1, k.c2, k.c3); },
      CheckImplicitSideErrorBound);
  EXPECT_EQ(o.violations, 0);
  EXPECT_EQ(p.violations, 0);
  EXPECT_EQ(q.violations, 0);
  std::cout << "[ bound    ] class " << InputClassName(c)
            << ": max |exact - value| / bound: orient " << o.max_error_over_bound << ", plane_side "
            << p.max_error_over_bound << ", implicit_side " << q.max_error_over_bound
            << " (finite bounds " << o.finite_bounds << ", " << p.finite_bounds << ", "
            << q.finite_bounds << " of " << kCases << ")\n";
  RecordProperty("orient_max_error_over_bound", std::to_string(o.max_error_over_bound));
  RecordProperty("plane_side_max_error_over_bound", std::to_string(p.max_error_over_bound));
  RecordProperty("implicit_side_max_error_over_bound", std::to_string(q.max_error_over_bound));
  if (c == InputClass::kNearDegenerate) {
    // On nearly degenerate input the rounding errors are as large as they get: the worst
    // observed error must come within a factor 1000 of the bound, or the bound is absurdly loose
    // (and the exact stage runs far more often than it needs to).
    EXPECT_EQ(o.finite_bounds, kCases);
    EXPECT_EQ(p.finite_bounds, kCases);
    EXPECT_EQ(q.finite_bounds, kCases);
    EXPECT_GE(o.max_error_over_bound, 1e-3) << "Orient triage bound absurdly loose";
    EXPECT_GE(p.max_error_over_bound, 1e-3) << "PlaneSide triage bound absurdly loose";
    EXPECT_GE(q.max_error_over_bound, 1e-3) << "ImplicitSide triage bound absurdly loose";
  }
}

// ---- Exact stages and their sub-stages. ----

TEST_P(CrossCheck, OrientExactStages) {
  const InputClass c = GetParam();
  ClassData& d = Data(c);
  Failures f(c);
  std::size_t safe = 0, refined = 0, expansion_gave_up = 0;
  for (std::size_t i = 0; i < d.orient().size(); ++i) {
    const OrientCase& k = d.orient()[i];
    const Sign ref = d.orient_ref()[i];
    const ri::Decided e = ri::OrientExact(k.x, k.a, k.b, k.c);
    if (e.sign != ref) f.Add("OrientExact", i, k, Got(e.sign, ref));
    if (e.stage == ri::Stage::kTriage) f.Add("OrientExact", i, k, "reported stage triage");
    const Sign g = ri::OrientGmp(k.x, k.a, k.b, k.c);
    if (g != ref) f.Add("OrientGmp", i, k, Got(g, ref));
    if (ri::OrientExpansionSafe(k.x, k.a, k.b, k.c)) {
      ++safe;
      const std::optional<Sign> r = ri::OrientRefine(k.x, k.a, k.b, k.c);
      if (r) {
        ++refined;
        if (*r == Sign::Zero) f.Add("OrientRefine", i, k, "refine returned Zero");
        if (*r != ref) f.Add("OrientRefine", i, k, Got(*r, ref));
      }
      const std::optional<Sign> x = ri::OrientExpansion(k.x, k.a, k.b, k.c);
      if (!x) {
        ++expansion_gave_up;
      } else if (*x != ref) {
        f.Add("OrientExpansion", i, k, Got(*x, ref));
      }
    }
  }
  EXPECT_EQ(f.count(), 0);
  if (c != InputClass::kExtreme) {
    EXPECT_EQ(safe, kCases) << "expansion-safe range too narrow";
  }
  std::cout << "[ exact    ] orient class " << InputClassName(c) << ": expansion-safe " << safe
            << ", refine certain " << refined << ", expansion gave up " << expansion_gave_up
            << "\n";
}

TEST_P(CrossCheck, PlaneSideExactStages) {
  const InputClass c = GetParam();
  ClassData& d = Data(c);
  Failures f(c);
  std::size_t safe = 0, expansion_gave_up = 0;
  for (std::size_t i = 0; i < d.plane_side().size(); ++i) {
    const PlaneSideCase& k = d.plane_side()[i];
    const Sign ref = d.plane_side_ref()[i];
    const ri::Decided e = ri::PlaneSideExact(k.x, k.n, k.v);
    if (e.sign != ref) f.Add("PlaneSideExact", i, k, Got(e.sign, ref));
    if (e.stage == ri::Stage::kTriage) f.Add("PlaneSideExact", i, k, "reported stage triage");
    const Sign g = ri::PlaneSideGmp(k.x, k.n, k.v);
    if (g != ref) f.Add("PlaneSideGmp", i, k, Got(g, ref));
    if (ri::PlaneSideExpansionSafe(k.x, k.n, k.v)) {
      ++safe;
      const std::optional<Sign> x = ri::PlaneSideExpansion(k.x, k.n, k.v);
      if (!x) {
        ++expansion_gave_up;
      } else if (*x != ref) {
        f.Add("PlaneSideExpansion", i, k, Got(*x, ref));
      }
    }
  }
  EXPECT_EQ(f.count(), 0);
  if (c != InputClass::kExtreme) {
    EXPECT_EQ(safe, kCases) << "expansion-safe range too narrow";
  }
  std::cout << "[ exact    ] plane_side class " << InputClassName(c) << ": expansion-safe " << safe
            << ", expansion gave up " << expansion_gave_up << "\n";
}

TEST_P(CrossCheck, ImplicitSideExactStages) {
  const InputClass c = GetParam();
  ClassData& d = Data(c);
  Failures f(c);
  std::size_t safe = 0, refined = 0, expansion_gave_up = 0;
  for (std::size_t i = 0; i < d.implicit_side().size(); ++i) {
    const ImplicitSideCase& k = d.implicit_side()[i];
    const Sign ref = d.implicit_side_ref()[i];
    const ri::Decided e = ri::ImplicitSideExact(k.x, k.c1, k.c2, k.c3);
    if (e.sign != ref) f.Add("ImplicitSideExact", i, k, Got(e.sign, ref));
    if (e.stage == ri::Stage::kTriage) f.Add("ImplicitSideExact", i, k, "reported stage triage");
    const Sign g = ri::ImplicitSideGmp(k.x, k.c1, k.c2, k.c3);
    if (g != ref) f.Add("ImplicitSideGmp", i, k, Got(g, ref));
    if (ri::ImplicitSideExpansionSafe(k.x, k.c1, k.c2, k.c3)) {
      ++safe;
      const std::optional<Sign> r = ri::ImplicitSideRefine(k.x, k.c1, k.c2, k.c3);
      if (r) {
        ++refined;
        if (*r == Sign::Zero) f.Add("ImplicitSideRefine", i, k, "refine returned Zero");
        if (*r != ref) f.Add("ImplicitSideRefine", i, k, Got(*r, ref));
      }
      const std::optional<Sign> x = ri::ImplicitSideExpansion(k.x, k.c1, k.c2, k.c3);
      if (!x) {
        ++expansion_gave_up;
      } else if (*x != ref) {
        f.Add("ImplicitSideExpansion", i, k, Got(*x, ref));
      }
    }
  }
  EXPECT_EQ(f.count(), 0);
  if (c != InputClass::kExtreme) {
    EXPECT_EQ(safe, kCases) << "expansion-safe range too narrow";
  }
  std::cout << "[ exact    ] implicit_side class " << InputClassName(c) << ": expansion-safe "
            << safe << ", refine certain " << refined << ", expansion gave up " << expansion_gave_up
            << "\n";
}

// ---- The generators themselves: every class exercises what it is meant to. ----

TEST_P(CrossCheck, GeneratorsCoverTheClass) {
  const InputClass c = GetParam();
  ClassData& d = Data(c);
  auto count = [](const std::vector<Sign>& v, Sign s) {
    return static_cast<std::size_t>(std::count(v.begin(), v.end(), s));
  };
  std::size_t holds = 0;
  std::vector<Sign> compare_signs;
  for (const auto& r : d.compare_ref()) {
    if (r.precondition_holds) {
      ++holds;
      compare_signs.push_back(r.sign);
    }
  }
  const std::vector<Sign>* all[] = {&d.orient_ref(), &d.plane_side_ref(), &d.implicit_side_ref(),
                                    &compare_signs};
  const char* names[] = {"orient", "plane_side", "implicit_side", "compare_along_arc"};
  for (int p = 0; p < 4; ++p) {
    const std::size_t neg = count(*all[p], Sign::Negative);
    const std::size_t zero = count(*all[p], Sign::Zero);
    const std::size_t pos = count(*all[p], Sign::Positive);
    std::cout << "[ signs    ] " << names[p] << " class " << InputClassName(c) << ": negative "
              << neg << ", zero " << zero << ", positive " << pos << "\n";
    EXPECT_GT(neg, all[p]->size() / 20) << names[p];
    EXPECT_GT(pos, all[p]->size() / 20) << names[p];
    if (c == InputClass::kExactDegenerate) {
      EXPECT_GT(zero, all[p]->size() / 5) << names[p];
    }
    if (c == InputClass::kRandom) {
      EXPECT_LT(zero, all[p]->size() / 100) << names[p];
    }
  }
  std::cout << "[ signs    ] compare_along_arc class " << InputClassName(c)
            << ": precondition holds on " << holds << " of " << kCases << "\n";
  EXPECT_GT(holds, kCases / 2);
  if (c != InputClass::kRandom) {
    EXPECT_LT(holds, kCases) << "no precondition failures tested";
  }
}

TEST_P(CrossCheck, GeneratorsAreDeterministic) {
  const InputClass c = GetParam();
  for (std::uint64_t i : {0ULL, 1ULL, 12345ULL, 999999ULL}) {
    EXPECT_EQ(Describe(GenerateOrient(c, kSeed, i)), Describe(GenerateOrient(c, kSeed, i)));
    EXPECT_EQ(Describe(GenerateImplicitSide(c, kSeed, i)),
              Describe(GenerateImplicitSide(c, kSeed, i)));
    EXPECT_NE(Describe(GenerateOrient(c, kSeed, i)), Describe(GenerateOrient(c, kSeed + 1, i)));
  }
  const auto v = GenerateCompareAlongArcCases(c, kSeed, 10);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(Describe(v[i]), Describe(GenerateCompareAlongArc(c, kSeed, i)));
  }
}

// ---- Generators: the same cases on every machine. ----

std::uint64_t Fnv1a(const std::string& s, std::uint64_t h) {
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return h;
}

// FNV-1a of Describe() of cases 0..999 of seed 42, per class and predicate, as produced by GCC 12
// and Clang 14 at -O0 and -O2 on x86-64. A change here means the cases changed: on purpose (then
// update the constants, and know that recorded (class, seed, index) reproducers no longer hold),
// or through a non-portable construction (unsequenced random draws, contraction, a library
// function that is not correctly rounded).
TEST(Generators, GoldenChecksums) {
  struct Golden {
    InputClass c;
    std::uint64_t orient, plane_side, implicit_side, compare;
  };
  const Golden golden[] = {
      {InputClass::kRandom, 0xc07fd89e6b6fadf8ULL, 0x2a49089cc5b2a7c7ULL, 0x8935243f97a2fd47ULL,
       0x6489ed254a44a4f4ULL},
      {InputClass::kNearDegenerate, 0x04a2d6722cf85915ULL, 0xb39a044f6aac42cdULL,
       0x66e9b0ad04ff4fbbULL, 0x69d776c4acbd55c7ULL},
      {InputClass::kExactDegenerate, 0x44b0b8ce64f8c24aULL, 0x57352b6fe7301d7cULL,
       0x8275ece70ef74f83ULL, 0x2403050e5a2b6e92ULL},
      {InputClass::kExtreme, 0x97419a5d9ee64b6fULL, 0x7e58652e3e8a3724ULL, 0x990b670e9bff8ce1ULL,
       0x2aa010af75a47f92ULL},
  };
  for (const Golden& g : golden) {
    std::uint64_t h[4] = {0xcbf29ce484222325ULL, 0xcbf29ce484222325ULL, 0xcbf29ce484222325ULL,
                          0xcbf29ce484222325ULL};
    for (std::uint64_t i = 0; i < 1000; ++i) {
      h[0] = Fnv1a(Describe(GenerateOrient(g.c, 42, i)), h[0]);
      h[1] = Fnv1a(Describe(GeneratePlaneSide(g.c, 42, i)), h[1]);
      h[2] = Fnv1a(Describe(GenerateImplicitSide(g.c, 42, i)), h[2]);
      h[3] = Fnv1a(Describe(GenerateCompareAlongArc(g.c, 42, i)), h[3]);
    }
    EXPECT_EQ(h[0], g.orient) << "orient " << InputClassName(g.c);
    EXPECT_EQ(h[1], g.plane_side) << "plane_side " << InputClassName(g.c);
    EXPECT_EQ(h[2], g.implicit_side) << "implicit_side " << InputClassName(g.c);
    EXPECT_EQ(h[3], g.compare) << "compare_along_arc " << InputClassName(g.c);
  }
}

TEST(Generators, ClassNames) {
  for (InputClass c : kAllInputClasses) EXPECT_EQ(ParseInputClass(InputClassName(c)), c);
  EXPECT_FALSE(ParseInputClass("Q").has_value());
  EXPECT_FALSE(ParseInputClass("").has_value());
}

// CGAL's exact kernel agrees with the reference's textbook determinant (tests the reference).
TEST_P(CrossCheck, ReferenceAgreesWithEpeck) {
  const InputClass c = GetParam();
  ClassData& d = Data(c);
  Failures f(c);
  for (std::size_t i = 0; i < d.orient().size(); i += 10) {
    const Sign e = EpeckOrient(d.orient()[i]);
    if (e != d.orient_ref()[i]) f.Add("EpeckOrient", i, d.orient()[i], Got(d.orient_ref()[i], e));
  }
  EXPECT_EQ(f.count(), 0);
}

// The reference in Mpzf agrees with the same formulas in Gmpq rationals (tests the reference).
TEST_P(CrossCheck, ReferenceAgreesWithGmpq) {
  const InputClass c = GetParam();
  ClassData& d = Data(c);
  Failures f(c);
  for (std::size_t i = 0; i < kCases; i += 10) {
    const Sign o = ReferenceOrientGmpq(d.orient()[i]);
    if (o != d.orient_ref()[i])
      f.Add("ReferenceOrientGmpq", i, d.orient()[i], Got(d.orient_ref()[i], o));
    const Sign p = ReferencePlaneSideGmpq(d.plane_side()[i]);
    if (p != d.plane_side_ref()[i]) {
      f.Add("ReferencePlaneSideGmpq", i, d.plane_side()[i], Got(d.plane_side_ref()[i], p));
    }
    const Sign q = ReferenceImplicitSideGmpq(d.implicit_side()[i]);
    if (q != d.implicit_side_ref()[i]) {
      f.Add("ReferenceImplicitSideGmpq", i, d.implicit_side()[i], Got(d.implicit_side_ref()[i], q));
    }
    const CompareAlongArcReference r = ReferenceCompareAlongArcGmpq(d.compare()[i]);
    if (r.precondition_holds != d.compare_ref()[i].precondition_holds ||
        r.sign != d.compare_ref()[i].sign) {
      f.Add("ReferenceCompareAlongArcGmpq", i, d.compare()[i],
            Got(d.compare_ref()[i].sign, r.sign));
    }
  }
  EXPECT_EQ(f.count(), 0);
}

INSTANTIATE_TEST_SUITE_P(Classes, CrossCheck, ::testing::ValuesIn(kAllInputClasses),
                         [](const ::testing::TestParamInfo<InputClass>& param_info) {
                           return std::string(InputClassName(param_info.param));
                         });

// ---- Non-finite input: every coordinate position of every predicate. ----

const double kBad[] = {std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()};

template <class F>
void ExpectNonFinite(F call, const std::string& where) {
  try {
    call();
    ADD_FAILURE() << where << ": no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNonFiniteInput) << where << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << where << ": wrong exception " << e.what();
  }
}

// Calls body(v) with v a copy of p with coordinate i replaced by bad, for every i and bad.
template <class Body>
void ForEachBadCoordinate(const Vec3& p, const std::string& name, Body body) {
  for (int i = 0; i < 3; ++i) {
    for (double bad : kBad) {
      Vec3 v = p;
      v[i] = bad;
      body(v, name + "[" + std::to_string(i) + "]=" + std::to_string(bad));
    }
  }
}

// Every circle of an implicit-side or compare case with one bad coordinate.
template <class Body>
void ForEachBadCircle(const GreatCircle& c, const std::string& name, Body body) {
  if (c.is_plane()) {
    ForEachBadCoordinate(c.n(), name + ".n", [&](const Vec3& v, const std::string& w) {
      body(GreatCircle::Plane(v), w);
    });
    return;
  }
  ForEachBadCoordinate(c.a(), name + ".a", [&](const Vec3& v, const std::string& w) {
    body(GreatCircle::Edge(v, c.b()), w);
  });
  ForEachBadCoordinate(c.b(), name + ".b", [&](const Vec3& v, const std::string& w) {
    body(GreatCircle::Edge(c.a(), v), w);
  });
}

TEST(NonFinite, Orient) {
  for (InputClass cl : {InputClass::kRandom, InputClass::kExactDegenerate}) {
    const OrientCase k = GenerateOrient(cl, kSeed, 3);
    using robust::Orient;
    ForEachBadCoordinate(k.x, "x", [&](const Vec3& v, const std::string& w) {
      ExpectNonFinite([&] { Orient(v, k.a, k.b, k.c); }, "Orient " + w);
    });
    ForEachBadCoordinate(k.a, "a", [&](const Vec3& v, const std::string& w) {
      ExpectNonFinite([&] { Orient(k.x, v, k.b, k.c); }, "Orient " + w);
    });
    ForEachBadCoordinate(k.b, "b", [&](const Vec3& v, const std::string& w) {
      ExpectNonFinite([&] { Orient(k.x, k.a, v, k.c); }, "Orient " + w);
    });
    ForEachBadCoordinate(k.c, "c", [&](const Vec3& v, const std::string& w) {
      ExpectNonFinite([&] { Orient(k.x, k.a, k.b, v); }, "Orient " + w);
    });
    // Repeated points (a shortcut could answer Zero before looking at the values).
    const Vec3 nan(std::numeric_limits<double>::quiet_NaN());
    ExpectNonFinite([&] { Orient(k.x, nan, nan, k.c); }, "Orient a == b == NaN");
    ExpectNonFinite([&] { Orient(nan, nan, k.b, k.c); }, "Orient x == a == NaN");
  }
}

TEST(NonFinite, PlaneSideAndCircleSide) {
  const PlaneSideCase k = GeneratePlaneSide(InputClass::kRandom, kSeed, 3);
  using robust::CircleSide;
  using robust::PlaneSide;
  ForEachBadCoordinate(k.x, "x", [&](const Vec3& v, const std::string& w) {
    ExpectNonFinite([&] { PlaneSide(v, k.n, k.v); }, "PlaneSide " + w);
    ExpectNonFinite([&] { CircleSide(v, GreatCircle::Plane(k.n), k.v); }, "CircleSide " + w);
    ExpectNonFinite([&] { CircleSide(v, GreatCircle::Edge(k.n, k.v), k.x); }, "CircleSide " + w);
  });
  ForEachBadCoordinate(k.n, "n", [&](const Vec3& v, const std::string& w) {
    ExpectNonFinite([&] { PlaneSide(k.x, v, k.v); }, "PlaneSide " + w);
    ExpectNonFinite([&] { CircleSide(k.x, GreatCircle::Plane(v), k.v); }, "CircleSide " + w);
    ExpectNonFinite([&] { CircleSide(k.x, GreatCircle::Edge(v, k.v), k.n); }, "CircleSide " + w);
  });
  ForEachBadCoordinate(k.v, "v", [&](const Vec3& v, const std::string& w) {
    ExpectNonFinite([&] { PlaneSide(k.x, k.n, v); }, "PlaneSide " + w);
    ExpectNonFinite([&] { CircleSide(k.x, GreatCircle::Plane(k.n), v); }, "CircleSide " + w);
    ExpectNonFinite([&] { CircleSide(k.x, GreatCircle::Edge(k.n, k.x), v); }, "CircleSide " + w);
  });
  // A zero normal or v == x must not hide a NaN.
  const Vec3 nan(std::numeric_limits<double>::quiet_NaN());
  ExpectNonFinite([&] { PlaneSide(k.x, Vec3(0.0), nan); }, "PlaneSide n = 0, v = NaN");
  ExpectNonFinite([&] { PlaneSide(nan, k.n, nan); }, "PlaneSide x == v == NaN");
}

TEST(NonFinite, ImplicitSide) {
  const Vec3 x(0.25, -0.5, 0.125);
  const GreatCircle e1 = GreatCircle::Edge(Vec3(1, 0, 0), Vec3(0, 1, 0));
  const GreatCircle e2 = GreatCircle::Edge(Vec3(0, 1, 1), Vec3(1, 0, -1));
  const GreatCircle e3 = GreatCircle::Edge(Vec3(-1, 2, 0), Vec3(0, 0, 3));
  const GreatCircle p = GreatCircle::Plane(Vec3(0, 0, 1));
  using robust::ImplicitSide;
  for (const auto& c : {std::array{e1, e2, e3}, std::array{p, e2, e3}, std::array{e1, p, e3},
                        std::array{e1, e2, p}}) {
    ForEachBadCoordinate(x, "x", [&](const Vec3& v, const std::string& w) {
      ExpectNonFinite([&] { ImplicitSide(v, c[0], c[1], c[2]); }, "ImplicitSide " + w);
    });
    ForEachBadCircle(c[0], "c1", [&](const GreatCircle& b, const std::string& w) {
      ExpectNonFinite([&] { ImplicitSide(x, b, c[1], c[2]); }, "ImplicitSide " + w);
      ExpectNonFinite([&] { ImplicitSide(x, b, b, c[2]); }, "ImplicitSide repeated " + w);
    });
    ForEachBadCircle(c[1], "c2", [&](const GreatCircle& b, const std::string& w) {
      ExpectNonFinite([&] { ImplicitSide(x, c[0], b, c[2]); }, "ImplicitSide " + w);
    });
    ForEachBadCircle(c[2], "c3", [&](const GreatCircle& b, const std::string& w) {
      ExpectNonFinite([&] { ImplicitSide(x, c[0], c[1], b); }, "ImplicitSide " + w);
    });
  }
}

TEST(NonFinite, CompareAlongArc) {
  const Vec3 x(0.0, 0.0, 0.0);
  const Vec3 a(1.0, 0.0, 0.5);
  const Vec3 b(0.0, 1.0, 0.5);
  const GreatCircle d1 = GreatCircle::Edge(Vec3(0, 0, 1), Vec3(1, 0.5, 0));
  const GreatCircle d2 = GreatCircle::Plane(Vec3(1, -2, 0));
  ASSERT_TRUE(ReferenceCompareAlongArc({x, a, b, d1, d2}).precondition_holds);
  using robust::CompareAlongArc;
  ForEachBadCoordinate(x, "x", [&](const Vec3& v, const std::string& w) {
    ExpectNonFinite([&] { CompareAlongArc(v, a, b, d1, d2); }, "CompareAlongArc " + w);
  });
  ForEachBadCoordinate(a, "a", [&](const Vec3& v, const std::string& w) {
    ExpectNonFinite([&] { CompareAlongArc(x, v, b, d1, d2); }, "CompareAlongArc " + w);
  });
  ForEachBadCoordinate(b, "b", [&](const Vec3& v, const std::string& w) {
    ExpectNonFinite([&] { CompareAlongArc(x, a, v, d1, d2); }, "CompareAlongArc " + w);
  });
  for (const GreatCircle& d : {d1, d2}) {
    ForEachBadCircle(d, "d1", [&](const GreatCircle& e, const std::string& w) {
      ExpectNonFinite([&] { CompareAlongArc(x, a, b, e, d2); }, "CompareAlongArc " + w);
      ExpectNonFinite([&] { CompareAlongArc(x, a, b, e, e); }, "CompareAlongArc d1 == d2, " + w);
    });
    ForEachBadCircle(d, "d2", [&](const GreatCircle& e, const std::string& w) {
      ExpectNonFinite([&] { CompareAlongArc(x, a, b, d1, e); }, "CompareAlongArc " + w);
    });
  }
}

// ---- Stage counters add up to the number of calls. ----

TEST(StageCounters, AddUpToCalls) {
  using robust::StageCounts;
  robust::ResetThreadPredicateStats();
  const robust::PredicateStats zero = robust::ThreadPredicateStats();
  EXPECT_EQ(zero.orient.total() + zero.plane_side.total() + zero.implicit_side.total() +
                zero.compare_along_arc.total(),
            0u);
  constexpr std::size_t kN = 2000;
  std::uint64_t orient = 0, plane = 0, implicit = 0, compare = 0;
  for (InputClass c : kAllInputClasses) {
    for (const auto& k : GenerateOrientCases(c, kSeed, kN)) {
      robust::Orient(k.x, k.a, k.b, k.c);
      robust::CircleSide(k.x, GreatCircle::Edge(k.a, k.b), k.c);  // counts under orient
      orient += 2;
    }
    for (const auto& k : GeneratePlaneSideCases(c, kSeed, kN)) {
      robust::PlaneSide(k.x, k.n, k.v);
      robust::CircleSide(k.x, GreatCircle::Plane(k.n), k.v);  // counts under plane_side
      plane += 2;
    }
    for (const auto& k : GenerateImplicitSideCases(c, kSeed, kN)) {
      robust::ImplicitSide(k.x, k.c1, k.c2, k.c3);
      ++implicit;
    }
    for (const auto& k : GenerateCompareAlongArcCases(c, kSeed, kN)) {
      if (!ReferenceCompareAlongArc(k).precondition_holds) continue;
      robust::CompareAlongArc(k.x, k.a, k.b, k.d1, k.d2);
      ++compare;
    }
  }
  const robust::PredicateStats s = robust::ThreadPredicateStats();
  EXPECT_EQ(s.orient.total(), orient);
  EXPECT_EQ(s.plane_side.total(), plane);
  EXPECT_EQ(s.implicit_side.total(), implicit);
  EXPECT_EQ(s.compare_along_arc.total(), compare);
  // Every stage of every predicate is reached on this mix, each on its own (PlaneSide has no
  // refine stage); robust/test/stages_test.cc's StagesReached tests each on a built input.
  const struct {
    const char* name;
    const StageCounts& c;
    bool has_refine;
  } predicates[] = {{"orient", s.orient, true},
                    {"plane_side", s.plane_side, false},
                    {"implicit_side", s.implicit_side, true},
                    {"compare_along_arc", s.compare_along_arc, true}};
  for (const auto& p : predicates) {
    EXPECT_GT(p.c.triage, 0u) << p.name;
    EXPECT_GT(p.c.shortcut, 0u) << p.name;
    if (p.has_refine) {
      EXPECT_GT(p.c.refine, 0u) << p.name;
    } else {
      EXPECT_EQ(p.c.refine, 0u) << p.name;
    }
    EXPECT_GT(p.c.expansion, 0u) << p.name;
    EXPECT_GT(p.c.gmp, 0u) << p.name;
  }
  robust::PredicateStats sum = s;
  sum += s;
  EXPECT_EQ(sum.orient.total(), 2 * orient);
  robust::ResetThreadPredicateStats();
  EXPECT_EQ(robust::ThreadPredicateStats().orient.total(), 0u);
}

}  // namespace
}  // namespace nusselt::verify
