// verify/src/fuzz_campaign.h — `nusselt-verify fuzz` and `nusselt-verify replay`.
//
// A campaign runs for a given wall time over the chosen classes. Workers (threads) take cases
// class by class, always from the class with the fewest cases so far, so every class gets
// about the same number of cases whatever they cost; case i of class C is Generate_C(seed, i)
// (fuzz_generate.h), and every check of fuzz_checks.h runs on it, except clip_nef
// (Nef_polyhedron_S2 needs milliseconds per operation), which a worker runs only while its time
// in clip_nef stays below nef_fraction of its elapsed time: the summary says on how many cases
// it ran.
//
// Each disagreement is kept (up to max_reproducers per class), minimised — faces removed one at a
// time, then vertices of faces with more than three, as long as the same check still disagrees
// (enclosure faces of closed cases stay) — and written to
//   DIR/repro-<class>-<seed>-<index>-<check>.json
// which `nusselt-verify replay FILE` re-runs (every check, clip_nef included).
//
// DIR/summary.json:
//   {"seed": N, "seconds": S, "threads": T, "disagreements": D,
//    "classes": {"coplanar": {"cases": .., "checks": .., "disagreements": .., "nef_sampled": ..,
//                              "seconds": .., "by_check": {"predicates": {"cases": ..,
//                              "comparisons": .., "disagreements": ..}, ...},
//                              "variants": {"overlap": .., ...}, "reproducers": [...]}, ...}}
// "cases": cases run; "checks": comparisons (fuzz_checks.h) over all checks; "disagreements":
// cases with at least one disagreement. DIR/summary.md has the same as tables.
//
// Adding a layer: write its generator (a FuzzCase) and its checks (fuzz_checks.h), and add one
// entry to FuzzClasses() in fuzz_campaign.cc naming them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz_case.h"
#include "fuzz_checks.h"

namespace nusselt::verify {

struct FuzzClass {
  const char* name;
  const char* description;
  FuzzCase (*generate)(std::uint64_t seed, std::uint64_t index);
  std::vector<const char*> checks;  // names in fuzz_checks.h
};

std::span<const FuzzClass> FuzzClasses();
const FuzzClass* FindFuzzClass(std::string_view name);

struct FuzzOptions {
  std::uint64_t seed = 1;
  double seconds = 60.0;
  std::vector<std::string> classes;  // empty: all
  unsigned threads = 1;
  std::filesystem::path out_dir = "fuzz-out";
  double nef_fraction = 0.2;        // share of each worker's time clip_nef may take
  std::size_t max_reproducers = 4;  // per class
  double minimize_seconds = 20.0;   // per reproducer
  bool progress = true;             // progress line on stderr
};

struct CheckTally {
  std::uint64_t cases = 0, comparisons = 0, disagreements = 0;
  std::uint64_t skipped = 0;           // cases where part of the check did not apply (CheckResult)
  std::map<std::string, double> sums;  // CheckResult::sums added up
};

struct Finding {
  FuzzCase c;
  std::string check;
  std::string detail;
  std::filesystem::path file;  // set when written
  std::size_t faces_before = 0;
};

struct FuzzClassOutcome {
  std::string name;
  std::uint64_t cases = 0, comparisons = 0, disagreements = 0, nef_sampled = 0;
  double seconds = 0.0;
  std::map<std::string, CheckTally> by_check;
  std::map<std::string, std::uint64_t> variants;
  std::vector<Finding> findings;  // up to max_reproducers
  void Add(const FuzzClassOutcome& o, std::size_t max_findings);
};

struct FuzzResult {
  FuzzOptions options;
  std::vector<FuzzClassOutcome> classes;
  double seconds = 0.0;
  std::uint64_t disagreements() const;
};

// Runs the campaign; minimises and writes reproducers, summary.json and summary.md into
// options.out_dir (throws std::runtime_error when a file cannot be written).
FuzzResult RunFuzzCampaign(const FuzzOptions& options);

nlohmann::ordered_json ToJson(const FuzzResult& result);
std::string SummaryMarkdown(const FuzzResult& result);

// Every check of the case's class (every check when the class is unknown) on one case; the
// checks that disagree first. Used by replay and the minimiser.
std::vector<CheckResult> RunCase(const FuzzCase& c, const CheckOptions& options);

// Removes faces and vertices while `check` still disagrees (see the file comment), for at most
// `seconds`.
FuzzCase Minimize(const FuzzCase& c, const std::string& check, double seconds);

}  // namespace nusselt::verify
