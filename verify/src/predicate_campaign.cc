// verify/src/predicate_campaign.cc — see predicate_campaign.h.
#include "predicate_campaign.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"
#include "reference.h"

namespace nusselt::verify {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The outcome of one case.
struct CaseCheck {
  bool agree = true;
  Sign reference = Sign::Zero;
  bool precondition_fails = false;
  std::string ours;  // filled only on disagreement
  std::string reference_text;
};

std::string ErrorText(const Error& e) {
  return std::string("error ") + ErrorCodeName(e.code()) + ": " + e.what();
}

// Runs `ours` (returning a Sign) and compares it with `ref`; the reference never expects an
// exception here.
template <class Ours>
CaseCheck CompareSign(Ours ours, Sign ref) {
  CaseCheck out;
  out.reference = ref;
  try {
    const Sign s = ours();
    if (s != ref) {
      out.agree = false;
      out.ours = SignName(s);
    }
  } catch (const Error& e) {
    out.agree = false;
    out.ours = ErrorText(e);
  } catch (const std::exception& e) {
    out.agree = false;
    out.ours = std::string("exception: ") + e.what();
  }
  if (!out.agree) out.reference_text = SignName(ref);
  return out;
}

// CompareAlongArc: the same sign when the reference's precondition holds, else nusselt::Error
// kPrecondition.
CaseCheck CheckCompareAlongArc(const CompareAlongArcCase& k) {
  const CompareAlongArcReference ref = ReferenceCompareAlongArc(k);
  if (ref.precondition_holds) {
    return CompareSign([&] { return robust::CompareAlongArc(k.x, k.a, k.b, k.d1, k.d2); },
                       ref.sign);
  }
  CaseCheck out;
  out.precondition_fails = true;
  try {
    const Sign s = robust::CompareAlongArc(k.x, k.a, k.b, k.d1, k.d2);
    out.agree = false;
    out.ours = SignName(s);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::kPrecondition) {
      out.agree = false;
      out.ours = ErrorText(e);
    }
  } catch (const std::exception& e) {
    out.agree = false;
    out.ours = std::string("exception: ") + e.what();
  }
  if (!out.agree) out.reference_text = "precondition fails (expected nusselt::Error kPrecondition)";
  return out;
}

std::string Text(const CaseCheck& k) {
  return k.agree ? std::string() : "ours " + k.ours + ", reference " + k.reference_text;
}

CaseCheck CheckCase(Predicate p, InputClass c, std::uint64_t seed, std::uint64_t i) {
  switch (p) {
    case Predicate::kOrient: {
      const OrientCase k = GenerateOrient(c, seed, i);
      return CompareSign([&] { return robust::Orient(k.x, k.a, k.b, k.c); }, ReferenceOrient(k));
    }
    case Predicate::kPlaneSide: {
      const PlaneSideCase k = GeneratePlaneSide(c, seed, i);
      return CompareSign([&] { return robust::PlaneSide(k.x, k.n, k.v); }, ReferencePlaneSide(k));
    }
    case Predicate::kImplicitSide: {
      const ImplicitSideCase k = GenerateImplicitSide(c, seed, i);
      return CompareSign([&] { return robust::ImplicitSide(k.x, k.c1, k.c2, k.c3); },
                         ReferenceImplicitSide(k));
    }
    case Predicate::kCompareAlongArc:
      break;
  }
  return CheckCompareAlongArc(GenerateCompareAlongArc(c, seed, i));
}

std::string DescribeCase(Predicate p, InputClass c, std::uint64_t seed, std::uint64_t i) {
  switch (p) {
    case Predicate::kOrient:
      return Describe(GenerateOrient(c, seed, i));
    case Predicate::kPlaneSide:
      return Describe(GeneratePlaneSide(c, seed, i));
    case Predicate::kImplicitSide:
      return Describe(GenerateImplicitSide(c, seed, i));
    case Predicate::kCompareAlongArc:
      break;
  }
  return Describe(GenerateCompareAlongArc(c, seed, i));
}

const robust::StageCounts& CountsOf(const robust::PredicateStats& s, Predicate p) {
  switch (p) {
    case Predicate::kOrient:
      return s.orient;
    case Predicate::kPlaneSide:
      return s.plane_side;
    case Predicate::kImplicitSide:
      return s.implicit_side;
    case Predicate::kCompareAlongArc:
      break;
  }
  return s.compare_along_arc;
}

// What one worker thread found.
struct WorkerResult {
  std::uint64_t cases = 0, disagreements = 0;
  std::uint64_t negative = 0, zero = 0, positive = 0, precondition_failures = 0;
  robust::StageCounts stages;
  std::optional<Disagreement> first;
};

constexpr std::uint64_t kChunk = 512;

PredicateOutcome RunOne(const CampaignOptions& o, Predicate p, bool tty_progress) {
  const auto t0 = Clock::now();
  std::atomic<std::uint64_t> next{0};
  std::atomic<std::uint64_t> done{0};
  std::atomic<std::uint64_t> found{0};
  const unsigned threads = std::max(1u, o.threads);
  std::vector<WorkerResult> results(threads);

  auto work = [&](WorkerResult& w) {
    robust::ResetThreadPredicateStats();
    for (;;) {
      const std::uint64_t begin = next.fetch_add(kChunk);
      if (begin >= o.cases) break;
      const std::uint64_t end = std::min(o.cases, begin + kChunk);
      for (std::uint64_t i = begin; i < end; ++i) {
        const CaseCheck k = CheckCase(p, o.input_class, o.seed, i);
        ++w.cases;
        if (k.precondition_fails) {
          ++w.precondition_failures;
        } else if (k.reference == Sign::Negative) {
          ++w.negative;
        } else if (k.reference == Sign::Zero) {
          ++w.zero;
        } else {
          ++w.positive;
        }
        if (!k.agree) {
          ++w.disagreements;
          found.fetch_add(1);
          if (!w.first || i < w.first->index) {
            w.first = Disagreement{p, i, DescribeCase(p, o.input_class, o.seed, i), k.ours,
                                   k.reference_text};
          }
        }
      }
      done.fetch_add(end - begin);
    }
    w.stages = CountsOf(robust::ThreadPredicateStats(), p);
  };

  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, std::ref(results[t]));
  if (!tty_progress) {
    work(results[0]);
  } else {
    // The calling thread works too; a helper thread draws the progress line.
    std::atomic<bool> finished{false};
    std::thread progress([&] {
      auto last = Clock::now();
      while (!finished.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (finished.load() || Clock::now() - last < std::chrono::seconds(2)) continue;
        last = Clock::now();
        const std::uint64_t d = done.load();
        std::fprintf(
            stderr, "\r\033[Knusselt-verify: %s %s %llu/%llu (%.0f%%), %llu disagreements, %.0f s",
            PredicateName(p), InputClassName(o.input_class), static_cast<unsigned long long>(d),
            static_cast<unsigned long long>(o.cases),
            o.cases ? 100.0 * static_cast<double>(d) / static_cast<double>(o.cases) : 100.0,
            static_cast<unsigned long long>(found.load()), SecondsSince(t0));
        std::fflush(stderr);
      }
    });
    work(results[0]);
    for (std::thread& t : pool) t.join();
    pool.clear();
    finished.store(true);
    progress.join();
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  for (std::thread& t : pool) t.join();

  PredicateOutcome out;
  out.predicate = p;
  for (const WorkerResult& w : results) {
    out.cases += w.cases;
    out.disagreements += w.disagreements;
    out.negative += w.negative;
    out.zero += w.zero;
    out.positive += w.positive;
    out.precondition_failures += w.precondition_failures;
    out.stages += w.stages;
    if (w.first && (!out.first || w.first->index < out.first->index)) out.first = w.first;
  }
  out.seconds = SecondsSince(t0);
  return out;
}

nlohmann::ordered_json StagesJson(const robust::StageCounts& s) {
  nlohmann::ordered_json j;
  j["triage"] = s.triage;
  j["shortcut"] = s.shortcut;
  j["refine"] = s.refine;
  j["expansion"] = s.expansion;
  j["gmp"] = s.gmp;
  return j;
}

nlohmann::ordered_json SharesJson(const robust::StageCounts& s) {
  const double total = static_cast<double>(s.total());
  auto share = [total](std::uint64_t n) {
    return total > 0.0 ? static_cast<double>(n) / total : 0.0;
  };
  nlohmann::ordered_json j;
  j["triage"] = share(s.triage);
  j["shortcut"] = share(s.shortcut);
  j["refine"] = share(s.refine);
  j["expansion"] = share(s.expansion);
  j["gmp"] = share(s.gmp);
  return j;
}

}  // namespace

const char* PredicateName(Predicate p) {
  switch (p) {
    case Predicate::kOrient:
      return "orient";
    case Predicate::kPlaneSide:
      return "plane_side";
    case Predicate::kImplicitSide:
      return "implicit_side";
    case Predicate::kCompareAlongArc:
      return "compare_along_arc";
  }
  return "?";
}

std::optional<Predicate> ParsePredicate(std::string_view name) {
  for (Predicate p : kAllPredicates) {
    if (name == PredicateName(p)) return p;
  }
  return std::nullopt;
}

std::uint64_t CampaignResult::disagreements() const {
  std::uint64_t n = 0;
  for (const PredicateOutcome& p : predicates) n += p.disagreements;
  return n;
}

CampaignResult RunPredicateCampaign(const CampaignOptions& options) {
  const auto t0 = Clock::now();
  const bool tty_progress = options.progress && isatty(STDERR_FILENO) == 1;
  CampaignResult result;
  result.options = options;
  for (Predicate p : options.predicates)
    result.predicates.push_back(RunOne(options, p, tty_progress));
  result.seconds = SecondsSince(t0);
  return result;
}

std::vector<std::filesystem::path> WriteDisagreementFiles(CampaignResult& result) {
  std::vector<std::filesystem::path> paths;
  const CampaignOptions& o = result.options;
  for (PredicateOutcome& p : result.predicates) {
    if (!p.first) continue;
    const Disagreement& d = *p.first;
    std::filesystem::create_directories(o.out_dir);
    const std::string name = std::string("disagreement-") + PredicateName(d.predicate) + "-" +
                             InputClassName(o.input_class) + "-" + std::to_string(o.seed) + "-" +
                             std::to_string(d.index) + ".txt";
    const std::filesystem::path path = o.out_dir / name;
    std::ofstream f(path);
    f << "predicate " << PredicateName(d.predicate) << "\n"
      << "class " << InputClassName(o.input_class) << "\n"
      << "seed " << o.seed << "\n"
      << "index " << d.index << "\n"
      << "ours " << d.ours << "\n"
      << "reference " << d.reference << "\n"
      << "# the case (hex floats)\n"
      << d.description;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + path.string());
    p.disagreement_file = path;
    paths.push_back(path);
  }
  return paths;
}

nlohmann::ordered_json ToJson(const CampaignResult& r) {
  nlohmann::ordered_json j;
  j["class"] = InputClassName(r.options.input_class);
  j["seed"] = r.options.seed;
  j["cases"] = r.options.cases;
  j["disagreements"] = r.disagreements();
  robust::StageCounts total;
  nlohmann::ordered_json preds = nlohmann::ordered_json::object();
  for (const PredicateOutcome& p : r.predicates) {
    nlohmann::ordered_json q;
    q["cases"] = p.cases;
    q["disagreements"] = p.disagreements;
    q["stages"] = StagesJson(p.stages);
    q["stage_shares"] = SharesJson(p.stages);
    nlohmann::ordered_json signs;
    signs["negative"] = p.negative;
    signs["zero"] = p.zero;
    signs["positive"] = p.positive;
    q["reference_signs"] = signs;
    if (p.predicate == Predicate::kCompareAlongArc) {
      q["precondition_failures"] = p.precondition_failures;
    }
    q["seconds"] = p.seconds;
    if (p.first) {
      q["first_disagreement"] = p.first->index;
      if (!p.disagreement_file.empty()) q["disagreement_file"] = p.disagreement_file.string();
    }
    preds[PredicateName(p.predicate)] = q;
    total += p.stages;
  }
  j["predicates"] = preds;
  j["stages"] = StagesJson(total);
  j["threads"] = r.options.threads;
  j["seconds"] = r.seconds;
  return j;
}

std::string CheckPredicateCase(const OrientCase& k) {
  return Text(CompareSign([&] { return robust::Orient(k.x, k.a, k.b, k.c); }, ReferenceOrient(k)));
}
std::string CheckPredicateCase(const PlaneSideCase& k) {
  return Text(CompareSign([&] { return robust::PlaneSide(k.x, k.n, k.v); }, ReferencePlaneSide(k)));
}
std::string CheckPredicateCase(const ImplicitSideCase& k) {
  return Text(CompareSign([&] { return robust::ImplicitSide(k.x, k.c1, k.c2, k.c3); },
                          ReferenceImplicitSide(k)));
}
std::string CheckPredicateCase(const CompareAlongArcCase& k) {
  return Text(CheckCompareAlongArc(k));
}

}  // namespace nusselt::verify
