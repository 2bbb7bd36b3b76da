// verify/src/clip_campaign.h — `nusselt-verify clip`: intersection, difference and union of
// generated polygon pairs (clip_cases.h) against CGAL Nef_polyhedron_S2 (nef_check.h).
//
// Pair i of class C is GenerateClipPair(C, seed, i). A pair disagrees when, for any of the three
// operations, the topology (pieces, holes) differs, the areas differ by more than 1e-12 sr, one of
// our outputs is not a valid region, or either side throws. The first disagreement of each
// class is written to out_dir/clip-disagreement-<class>-<seed>-<index>.txt.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clip_cases.h"
#include "nef_check.h"

namespace nusselt::verify {

inline constexpr double kClipAreaTolerance = 1e-12;

struct ClipCampaignOptions {
  std::uint64_t seed = 1;
  std::uint64_t pairs = 100;  // per class
  std::vector<ClipClass> classes{std::begin(kAllClipClasses), std::end(kAllClipClasses)};
  unsigned threads = 1;
  std::filesystem::path out_dir = ".";
  bool progress = false;  // a progress line on stderr (only when it is a terminal)
};

struct ClipClassOutcome {
  ClipClass cls = ClipClass::kConvex;
  std::uint64_t pairs = 0;
  std::uint64_t topology_disagreements = 0;  // pairs with a topology difference in some op
  std::uint64_t area_disagreements = 0;      // pairs with an area difference > tolerance
  std::uint64_t invalid_outputs = 0;         // pairs with an invalid output of ours
  std::uint64_t errors = 0;                  // pairs where either side threw
  double max_area_difference = 0.0;
  double ours_seconds = 0.0, nef_seconds = 0.0;  // the operations only, summed over pairs
  // What the class exercised (summed over pairs, per operation: intersection, difference,
  // union).
  std::uint64_t empty[3] = {0, 0, 0};
  std::uint64_t multi_piece[3] = {0, 0, 0};
  std::uint64_t with_holes[3] = {0, 0, 0};
  std::optional<std::uint64_t> first_index;  // the lowest-index disagreement
  std::string first_detail;
  std::filesystem::path disagreement_file;

  std::uint64_t disagreements() const {
    return topology_disagreements + area_disagreements + invalid_outputs + errors;
  }
  // Merges a worker's outcome for the same class.
  void Add(const ClipClassOutcome& o);
};

struct ClipCampaignResult {
  ClipCampaignOptions options;
  std::vector<ClipClassOutcome> classes;
  double seconds = 0.0;
  std::uint64_t disagreements() const;
};

ClipCampaignResult RunClipCampaign(const ClipCampaignOptions& options);

// Writes the first disagreement of every class that has one (creating out_dir); returns the
// paths. Throws std::runtime_error when a file cannot be written.
std::vector<std::filesystem::path> WriteClipDisagreementFiles(ClipCampaignResult& result);

// The JSON report printed by `nusselt-verify clip`.
nlohmann::ordered_json ToJson(const ClipCampaignResult& result);

// The verdict on one checked pair, as the campaign counts it: empty when every operation agrees
// with Nef_S2 (topology, area to kClipAreaTolerance, our output valid) and neither side threw,
// else one line per operation that differed.
std::string NefDisagreement(const ClipCheck& c);

}  // namespace nusselt::verify
