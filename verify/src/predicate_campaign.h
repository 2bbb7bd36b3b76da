// verify/src/predicate_campaign.h — `nusselt-verify predicates`: every predicate against the
// exact reference on generated cases of one class.
//
// Case i of predicate P is GenerateP(class, seed, i) (cases.h); the public predicate's answer is
// compared with the reference (reference.h): the same sign, or for CompareAlongArc with a failed
// precondition, nusselt::Error with code kPrecondition. Any other outcome, an exception included,
// is a disagreement. The stage counters of robust/ (stats.h) are collected from every worker.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cases.h"
#include "nusselt/robust/stats.h"

namespace nusselt::verify {

enum class Predicate { kOrient, kPlaneSide, kImplicitSide, kCompareAlongArc };
inline constexpr Predicate kAllPredicates[] = {Predicate::kOrient, Predicate::kPlaneSide,
                                               Predicate::kImplicitSide,
                                               Predicate::kCompareAlongArc};

// "orient", "plane_side", "implicit_side", "compare_along_arc".
const char* PredicateName(Predicate p);
std::optional<Predicate> ParsePredicate(std::string_view name);

struct CampaignOptions {
  InputClass input_class = InputClass::kRandom;
  std::uint64_t seed = 1;
  std::uint64_t cases = 10000;  // per predicate
  std::vector<Predicate> predicates{std::begin(kAllPredicates), std::end(kAllPredicates)};
  std::filesystem::path out_dir = ".";  // where disagreement files go
  unsigned threads = 1;
  bool progress = false;  // one overwritten progress line on stderr every ~2 s
};

// One case on which the predicate and the reference differ.
struct Disagreement {
  Predicate predicate;
  std::uint64_t index;
  std::string description;  // Describe(case): hex floats
  std::string ours;         // "positive", ..., or "error <code>: <message>"
  std::string reference;    // "positive", ..., or "precondition fails"
};

struct PredicateOutcome {
  Predicate predicate;
  std::uint64_t cases = 0;
  std::uint64_t disagreements = 0;
  std::uint64_t negative = 0, zero = 0, positive = 0;  // reference signs
  std::uint64_t precondition_failures = 0;             // CompareAlongArc only
  robust::StageCounts stages;
  double seconds = 0.0;
  std::optional<Disagreement> first;        // the lowest-index disagreement
  std::filesystem::path disagreement_file;  // set by WriteDisagreementFiles
};

struct CampaignResult {
  CampaignOptions options;
  std::vector<PredicateOutcome> predicates;
  double seconds = 0.0;
  std::uint64_t disagreements() const;
};

CampaignResult RunPredicateCampaign(const CampaignOptions& options);

// Writes the first disagreement of every predicate that has one to
// out_dir/disagreement-<pred>-<class>-<seed>-<index>.txt (creating out_dir), records the path in
// the outcome and returns the paths. Throws std::runtime_error when a file cannot be written.
std::vector<std::filesystem::path> WriteDisagreementFiles(CampaignResult& result);

// The JSON report printed by `nusselt-verify predicates`.
nlohmann::ordered_json ToJson(const CampaignResult& result);

// One case, however it was made (the fuzz campaign derives them from scenes): the public
// predicate against the reference, as in the campaign. Empty when they agree, else
// "ours <sign or error>, reference <sign or precondition>".
std::string CheckPredicateCase(const OrientCase& k);
std::string CheckPredicateCase(const PlaneSideCase& k);
std::string CheckPredicateCase(const ImplicitSideCase& k);
std::string CheckPredicateCase(const CompareAlongArcCase& k);

}  // namespace nusselt::verify
