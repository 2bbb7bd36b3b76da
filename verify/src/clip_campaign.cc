// verify/src/clip_campaign.cc — `nusselt-verify clip` (see clip_campaign.h).
#include "clip_campaign.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "nef_check.h"

namespace nusselt::verify {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string SummaryText(const RegionSummary& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "pieces %d holes %d area %.17g", s.pieces, s.holes, s.area);
  return buf;
}

// Checks one pair; returns an empty string when it agrees, else what differed.
std::string CheckOne(const ClipPair& pair, ClipClassOutcome& o) {
  const ClipCheck c = CheckAgainstNef(pair);
  ++o.pairs;
  o.ours_seconds += c.ours_seconds;
  o.nef_seconds += c.nef_seconds;
  if (!c.error.empty()) {
    ++o.errors;
    return "error: " + c.error;
  }
  std::string detail;
  bool topo = false, area = false, invalid = false;
  for (int i = 0; i < 3; ++i) {
    const OpCheck& k = c.op[i];
    const char* name = BooleanOpName(static_cast<hemisphere::BooleanOp>(i));
    const double diff = std::fabs(k.ours.area - k.nef.area);
    o.max_area_difference = std::max(o.max_area_difference, diff);
    if (k.nef.pieces == 0) ++o.empty[i];
    if (k.nef.pieces > 1) ++o.multi_piece[i];
    if (k.nef.holes > 0) ++o.with_holes[i];
    const bool t = !k.topology_agrees(), a = !(diff <= kClipAreaTolerance), v = !k.ours_valid;
    if (t || a || v) {
      detail += std::string(name) + ": ours " + SummaryText(k.ours) + "; nef " +
                SummaryText(k.nef) + (v ? "; ours invalid: " + k.invalid_reason : "") + "\n";
    }
    topo |= t;
    area |= a;
    invalid |= v;
  }
  o.topology_disagreements += topo;
  o.area_disagreements += area;
  o.invalid_outputs += invalid;
  return detail;
}

ClipClassOutcome RunClass(const ClipCampaignOptions& opt, ClipClass cls, bool tty) {
  const unsigned threads = std::max(1u, opt.threads);
  std::vector<ClipClassOutcome> parts(threads);
  std::atomic<std::uint64_t> next{0}, done{0};
  std::mutex first_mutex;
  std::optional<std::uint64_t> first_index;
  std::string first_detail;
  const auto work = [&](unsigned t) {
    ClipClassOutcome& o = parts[t];
    o.cls = cls;
    for (;;) {
      const std::uint64_t i = next.fetch_add(1);
      if (i >= opt.pairs) break;
      const ClipPair pair = GenerateClipPair(cls, opt.seed, i);
      const std::string detail = CheckOne(pair, o);
      if (!detail.empty()) {
        std::lock_guard<std::mutex> lock(first_mutex);
        if (!first_index || i < *first_index) {
          first_index = i;
          first_detail = detail;
        }
      }
      const std::uint64_t d = done.fetch_add(1) + 1;
      if (tty && (d % 64 == 0 || d == opt.pairs)) {
        std::fprintf(stderr, "\r%s: %llu / %llu", ClipClassName(cls),
                     static_cast<unsigned long long>(d),
                     static_cast<unsigned long long>(opt.pairs));
      }
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
    for (std::thread& th : pool) th.join();
  }
  if (tty) std::fprintf(stderr, "\n");
  ClipClassOutcome out;
  out.cls = cls;
  for (const ClipClassOutcome& p : parts) out.Add(p);
  out.first_index = first_index;
  out.first_detail = first_detail;
  return out;
}

}  // namespace

void ClipClassOutcome::Add(const ClipClassOutcome& o) {
  pairs += o.pairs;
  topology_disagreements += o.topology_disagreements;
  area_disagreements += o.area_disagreements;
  invalid_outputs += o.invalid_outputs;
  errors += o.errors;
  max_area_difference = std::max(max_area_difference, o.max_area_difference);
  ours_seconds += o.ours_seconds;
  nef_seconds += o.nef_seconds;
  for (int i = 0; i < 3; ++i) {
    empty[i] += o.empty[i];
    multi_piece[i] += o.multi_piece[i];
    with_holes[i] += o.with_holes[i];
  }
}

std::uint64_t ClipCampaignResult::disagreements() const {
  std::uint64_t n = 0;
  for (const ClipClassOutcome& c : classes) n += c.disagreements();
  return n;
}

ClipCampaignResult RunClipCampaign(const ClipCampaignOptions& options) {
  const auto t0 = Clock::now();
  const bool tty = options.progress && isatty(STDERR_FILENO) == 1;
  ClipCampaignResult r;
  r.options = options;
  for (ClipClass c : options.classes) r.classes.push_back(RunClass(options, c, tty));
  r.seconds = SecondsSince(t0);
  return r;
}

std::vector<std::filesystem::path> WriteClipDisagreementFiles(ClipCampaignResult& result) {
  std::vector<std::filesystem::path> paths;
  const ClipCampaignOptions& o = result.options;
  for (ClipClassOutcome& c : result.classes) {
    if (!c.first_index) continue;
    std::filesystem::create_directories(o.out_dir);
    const std::string name = std::string("clip-disagreement-") + ClipClassName(c.cls) + "-" +
                             std::to_string(o.seed) + "-" + std::to_string(*c.first_index) + ".txt";
    const std::filesystem::path path = o.out_dir / name;
    std::ofstream f(path);
    f << "class " << ClipClassName(c.cls) << "\n"
      << "seed " << o.seed << "\n"
      << "index " << *c.first_index << "\n"
      << c.first_detail << "# the pair (hex floats)\n"
      << Describe(GenerateClipPair(c.cls, o.seed, *c.first_index));
    f.close();
    if (!f) throw std::runtime_error("cannot write " + path.string());
    c.disagreement_file = path;
    paths.push_back(path);
  }
  return paths;
}

nlohmann::ordered_json ToJson(const ClipCampaignResult& r) {
  nlohmann::ordered_json j;
  j["command"] = "clip";
  j["seed"] = r.options.seed;
  j["pairs_per_class"] = r.options.pairs;
  j["area_tolerance"] = kClipAreaTolerance;
  j["disagreements"] = r.disagreements();
  nlohmann::ordered_json classes = nlohmann::ordered_json::object();
  for (const ClipClassOutcome& c : r.classes) {
    nlohmann::ordered_json q;
    q["pairs"] = c.pairs;
    q["disagreements"] = c.disagreements();
    q["topology_disagreements"] = c.topology_disagreements;
    q["area_disagreements"] = c.area_disagreements;
    q["invalid_outputs"] = c.invalid_outputs;
    q["errors"] = c.errors;
    q["max_area_difference"] = c.max_area_difference;
    const double n = c.pairs > 0 ? static_cast<double>(c.pairs) : 1.0;
    q["ours_seconds_per_pair"] = c.ours_seconds / n;  // three operations per pair
    q["nef_seconds_per_pair"] = c.nef_seconds / n;
    nlohmann::ordered_json ex;
    for (int i = 0; i < 3; ++i) {
      nlohmann::ordered_json e;
      e["empty"] = c.empty[i];
      e["several_pieces"] = c.multi_piece[i];
      e["with_holes"] = c.with_holes[i];
      ex[BooleanOpName(static_cast<hemisphere::BooleanOp>(i))] = e;
    }
    q["exercised"] = ex;
    if (c.first_index) q["first_disagreement"] = *c.first_index;
    if (!c.disagreement_file.empty()) q["disagreement_file"] = c.disagreement_file.string();
    classes[ClipClassName(c.cls)] = q;
  }
  j["classes"] = classes;
  j["seconds"] = r.seconds;
  return j;
}

std::string NefDisagreement(const ClipCheck& c) {
  if (!c.error.empty()) return "error: " + c.error;
  std::string detail;
  for (int i = 0; i < 3; ++i) {
    const OpCheck& k = c.op[i];
    const double diff = std::fabs(k.ours.area - k.nef.area);
    const bool v = !k.ours_valid;
    if (!k.topology_agrees() || !(diff <= kClipAreaTolerance) || v) {
      detail += std::string(BooleanOpName(static_cast<hemisphere::BooleanOp>(i))) + ": ours " +
                SummaryText(k.ours) + "; nef " + SummaryText(k.nef) +
                (v ? "; ours invalid: " + k.invalid_reason : "") + "\n";
    }
  }
  return detail;
}

}  // namespace nusselt::verify
