// verify/src/fuzz_campaign.cc — the fuzz campaign runner, minimiser and reports
// (fuzz_campaign.h).
#include "fuzz_campaign.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "fuzz_generate.h"
#include "fuzz_reference.h"

namespace nusselt::verify {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const std::vector<const char*> kSceneChecks{"predicates", "split",        "clip_nef",
                                            "visibility", "lone_emitter", "parallel_rectangles"};

const std::vector<const char*> kBoundsChecks{"bounds"};

const FuzzClass kClasses[] = {
    {"coplanar",
     "patches in one plane: overlapping, sharing edges, nested; x in the plane or off it",
     GenerateCoplanar, kSceneChecks},
    {"touching",
     "T-junctions, shared edges and vertices, a vertex on a face, walls on the horizon, points on "
     "the same rays from x",
     GenerateTouching, kSceneChecks},
    {"interpenetrating",
     "piercing edges, polygons crossing along a segment, boxes through boxes, cyclic overlaps",
     GenerateInterpenetrating, kSceneChecks},
    {"near", "the above moved by ulps, scaled to 1e-200 .. 1e200, tiny far and huge close polygons",
     GenerateNear, kSceneChecks},
    {"scene", "closed rooms with furniture: the visible form factors sum to 1", GenerateScene,
     kSceneChecks},
    {"bounds",
     "furnished rooms through the octree: every voxel's exact occluded contribution (brute force) "
     "<= its conservative bound; eq8 exceedances and contribution/bound counted",
     GenerateBounds, kBoundsChecks},
};

CheckResult RunOneCheck(const FuzzCase& c, const std::string& check, const CheckOptions& o) {
  const CheckSpec* k = FindCheck(check);
  return k ? k->run(c, o) : CheckResult{};
}

std::string ReproducerName(const Finding& f) {
  return "repro-" + f.c.cls + "-" + std::to_string(f.c.seed) + "-" + std::to_string(f.c.index) +
         "-" + f.check + ".json";
}

void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

std::span<const FuzzClass> FuzzClasses() { return kClasses; }

const FuzzClass* FindFuzzClass(std::string_view name) {
  for (const FuzzClass& c : kClasses) {
    if (name == c.name) return &c;
  }
  return nullptr;
}

void FuzzClassOutcome::Add(const FuzzClassOutcome& o, std::size_t max_findings) {
  cases += o.cases;
  comparisons += o.comparisons;
  disagreements += o.disagreements;
  nef_sampled += o.nef_sampled;
  seconds += o.seconds;
  for (const auto& [k, t] : o.by_check) {
    CheckTally& q = by_check[k];
    q.cases += t.cases;
    q.comparisons += t.comparisons;
    q.disagreements += t.disagreements;
    q.skipped += t.skipped;
    for (const auto& [key, v] : t.sums) q.sums[key] += v;
  }
  for (const auto& [k, n] : o.variants) variants[k] += n;
  for (const Finding& f : o.findings) {
    if (findings.size() < max_findings) findings.push_back(f);
  }
}

std::uint64_t FuzzResult::disagreements() const {
  std::uint64_t n = 0;
  for (const FuzzClassOutcome& c : classes) n += c.disagreements;
  return n;
}

std::vector<CheckResult> RunCase(const FuzzCase& c, const CheckOptions& options) {
  std::vector<CheckResult> out;
  const FuzzClass* cls = FindFuzzClass(c.cls);
  if (cls) {
    for (const char* name : cls->checks) out.push_back(RunOneCheck(c, name, options));
  } else {
    for (const CheckSpec& k : AllChecks()) out.push_back(k.run(c, options));
  }
  std::stable_sort(out.begin(), out.end(), [](const CheckResult& a, const CheckResult& b) {
    return (a.disagreement_count > 0) > (b.disagreement_count > 0);
  });
  return out;
}

FuzzCase Minimize(const FuzzCase& c, const std::string& check, double seconds) {
  const auto t0 = Clock::now();
  const CheckOptions all{true};
  FuzzCase best = c;
  const auto still = [&](const FuzzCase& k) {
    try {
      return RunOneCheck(k, check, all).disagreement_count > 0;
    } catch (const std::exception&) {
      return false;  // a check that throws is not the same disagreement
    }
  };
  bool progress = true;
  while (progress && SecondsSince(t0) < seconds) {
    progress = false;
    for (std::size_t i = best.faces.size(); i-- > 0 && SecondsSince(t0) < seconds;) {
      if (best.faces.size() <= 1) break;
      if (best.closed && best.faces[i].enclosure) continue;
      if (best.parallel_rectangles && i == best.emitter) continue;
      FuzzCase k = best;
      k.faces.erase(k.faces.begin() + static_cast<long>(i));
      if (k.parallel_rectangles && i < k.emitter) --k.emitter;
      if (still(k)) {
        best = std::move(k);
        progress = true;
      }
    }
    for (std::size_t i = 0; i < best.faces.size() && SecondsSince(t0) < seconds; ++i) {
      if (best.parallel_rectangles || (best.closed && best.faces[i].enclosure)) continue;
      for (std::size_t j = best.faces[i].face.vertices.size(); j-- > 0;) {
        if (best.faces[i].face.vertices.size() <= 3) break;
        FuzzCase k = best;
        k.faces[i].face.vertices.erase(k.faces[i].face.vertices.begin() + static_cast<long>(j));
        if (still(k)) {
          best = std::move(k);
          progress = true;
        }
      }
    }
  }
  return best;
}

namespace {

// The classes the options name (all when none), each once, in the order given.
std::vector<const FuzzClass*> SelectClasses(const FuzzOptions& options) {
  std::vector<const FuzzClass*> classes;
  if (options.classes.empty()) {
    for (const FuzzClass& c : kClasses) classes.push_back(&c);
    return classes;
  }
  for (const std::string& n : options.classes) {
    const FuzzClass* c = FindFuzzClass(n);
    if (!c) throw std::runtime_error("unknown class " + n);
    if (std::find(classes.begin(), classes.end(), c) == classes.end()) classes.push_back(c);
  }
  return classes;
}

// A check (or the generator, name "generator") that threw: one comparison, one disagreement.
CheckResult Threw(const char* name, const char* stage, const std::exception& e) {
  CheckResult r;
  r.name = name;
  r.applied = true;
  r.comparisons = 1;
  r.disagreement_count = 1;
  r.disagreements.push_back(std::string("the ") + stage + " threw: " + e.what());
  return r;
}

// One worker's state: the time its Nef_S2 checks took, against the share they may take.
struct WorkerClock {
  Clock::time_point start = Clock::now();
  double nef_seconds = 0.0;
};

// Generates case `index` of cls and runs its checks; the Nef_S2 check only while the worker's
// share of time for it is not used up (counted in o.nef_sampled).
std::vector<CheckResult> RunGeneratedCase(const FuzzClass& cls, const FuzzOptions& options,
                                          std::uint64_t index, WorkerClock& clock,
                                          FuzzClassOutcome& o, FuzzCase* c) {
  std::vector<CheckResult> results;
  try {
    *c = cls.generate(options.seed, index);
  } catch (const std::exception& e) {
    results.push_back(Threw("generator", "generator", e));
    return results;
  }
  for (const char* name : cls.checks) {
    CheckOptions co;
    const bool is_nef = std::string_view(name) == "clip_nef";
    co.nef = is_nef && clock.nef_seconds <= options.nef_fraction * SecondsSince(clock.start);
    const auto k0 = Clock::now();
    try {
      results.push_back(RunOneCheck(*c, name, co));
    } catch (const std::exception& e) {
      results.push_back(Threw(name, "check", e));
    }
    if (is_nef && co.nef) {
      clock.nef_seconds += SecondsSince(k0);
      if (results.back().applied) ++o.nef_sampled;
    }
  }
  return results;
}

// Adds one case's check results to its class's tally; keeps its first disagreement as a finding
// (up to max_reproducers per class). Returns whether the case disagrees.
bool TallyCase(const FuzzCase& c, const std::vector<CheckResult>& results,
               std::size_t max_reproducers, FuzzClassOutcome& o) {
  ++o.cases;
  ++o.variants[c.variant];
  bool bad = false;
  for (const CheckResult& r : results) {
    CheckTally& q = o.by_check[r.name];
    q.cases += r.applied;
    q.comparisons += r.comparisons;
    q.disagreements += r.disagreement_count > 0;
    q.skipped += r.skipped;
    for (const auto& [name, v] : r.sums) q.sums[name] += v;
    o.comparisons += r.comparisons;
    if (r.disagreement_count > 0 && !bad) {
      bad = true;
      if (o.findings.size() < max_reproducers) {
        std::string detail;
        for (const std::string& d : r.disagreements) detail += d + "\n";
        o.findings.push_back(Finding{c, r.name, detail, {}, c.faces.size()});
      }
    }
  }
  o.disagreements += bad;
  return bad;
}

// The progress line on stderr until the deadline: rewritten in place on a terminal (every
// second), one line every 15 s otherwise.
void ShowProgress(const FuzzOptions& options, const std::vector<const FuzzClass*>& classes,
                  const std::vector<std::atomic<std::uint64_t>>& next,
                  const std::atomic<std::uint64_t>& found, Clock::time_point t0,
                  Clock::time_point deadline) {
  const bool tty = isatty(STDERR_FILENO) == 1;
  double last = -1e9;
  while (Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double el = SecondsSince(t0);
    if (el - last < (tty ? 1.0 : 15.0) && Clock::now() < deadline) continue;
    last = el;
    std::string line = "fuzz " + std::to_string(static_cast<int>(el)) + "/" +
                       std::to_string(static_cast<int>(options.seconds)) + " s:";
    for (std::size_t k = 0; k < classes.size(); ++k) {
      line += std::string(" ") + classes[k]->name + " " + std::to_string(next[k].load());
    }
    line += ", disagreements " + std::to_string(found.load());
    std::fprintf(stderr, tty ? "\r%s\033[K" : "%s\n", line.c_str());
  }
  if (tty) std::fprintf(stderr, "\n");
}

// Minimises every finding (but the generator's) and writes it as a reproducer into out_dir.
void WriteFindings(const FuzzOptions& options, std::vector<FuzzClassOutcome>& classes) {
  std::filesystem::create_directories(options.out_dir);
  for (FuzzClassOutcome& o : classes) {
    for (Finding& f : o.findings) {
      if (options.progress) {
        std::fprintf(stderr, "fuzz: minimising %s case %llu (%s, %zu faces)\n", o.name.c_str(),
                     static_cast<unsigned long long>(f.c.index), f.check.c_str(), f.c.faces.size());
      }
      if (f.check != "generator") {
        f.c = Minimize(f.c, f.check, options.minimize_seconds);
        for (const CheckResult& r : RunCase(f.c, CheckOptions{true})) {
          if (r.name == f.check && !r.disagreements.empty()) {
            f.detail.clear();
            for (const std::string& d : r.disagreements) f.detail += d + "\n";
          }
        }
      }
      f.file = options.out_dir / ReproducerName(f);
      WriteReproducer(f.file, Reproducer{f.c, f.check, f.detail});
    }
  }
}

}  // namespace

FuzzResult RunFuzzCampaign(const FuzzOptions& options) {
  const auto t0 = Clock::now();
  const std::vector<const FuzzClass*> classes = SelectClasses(options);
  const std::size_t nc = classes.size();
  const unsigned threads = std::max(1u, options.threads);
  std::vector<std::atomic<std::uint64_t>> next(nc);  // the next case index of each class
  std::atomic<std::uint64_t> found{0};
  std::vector<std::vector<FuzzClassOutcome>> parts(threads, std::vector<FuzzClassOutcome>(nc));
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(options.seconds));

  // Each worker takes the next case of the class that has run the fewest so far.
  const auto work = [&](unsigned t) {
    WorkerClock clock;
    while (Clock::now() < deadline) {
      std::size_t ci = 0;
      for (std::size_t k = 1; k < nc; ++k) {
        if (next[k].load() < next[ci].load()) ci = k;
      }
      const std::uint64_t index = next[ci].fetch_add(1);
      FuzzClassOutcome& o = parts[t][ci];
      o.name = classes[ci]->name;
      const auto c0 = Clock::now();
      FuzzCase c;
      const std::vector<CheckResult> results =
          RunGeneratedCase(*classes[ci], options, index, clock, o, &c);
      if (TallyCase(c, results, options.max_reproducers, o)) found.fetch_add(1);
      o.seconds += SecondsSince(c0);
    }
    ReleaseReferenceCaches();
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
  if (options.progress) ShowProgress(options, classes, next, found, t0, deadline);
  for (std::thread& th : pool) th.join();

  FuzzResult result;
  result.options = options;
  for (std::size_t k = 0; k < nc; ++k) {
    FuzzClassOutcome out;
    out.name = classes[k]->name;
    for (unsigned t = 0; t < threads; ++t) out.Add(parts[t][k], options.max_reproducers);
    result.classes.push_back(std::move(out));
  }
  WriteFindings(options, result.classes);
  result.seconds = SecondsSince(t0);
  WriteText(options.out_dir / "summary.json", ToJson(result).dump(2) + "\n");
  WriteText(options.out_dir / "summary.md", SummaryMarkdown(result));
  return result;
}

nlohmann::ordered_json ToJson(const FuzzResult& r) {
  nlohmann::ordered_json j;
  j["seed"] = r.options.seed;
  j["seconds"] = r.options.seconds;
  j["wall_seconds"] = r.seconds;
  j["threads"] = r.options.threads;
  j["nef_fraction"] = r.options.nef_fraction;
  j["disagreements"] = r.disagreements();
  nlohmann::ordered_json classes = nlohmann::ordered_json::object();
  for (const FuzzClassOutcome& c : r.classes) {
    nlohmann::ordered_json q;
    q["cases"] = c.cases;
    q["checks"] = c.comparisons;
    q["disagreements"] = c.disagreements;
    q["nef_sampled"] = c.nef_sampled;
    q["seconds"] = c.seconds;
    // skipped: cases in which part of a check did not apply (CheckResult::skipped); the class's
    // figure is the sum over its checks.
    std::uint64_t skipped = 0;
    nlohmann::ordered_json by = nlohmann::ordered_json::object();
    for (const auto& [k, t] : c.by_check) {
      by[k] = {{"cases", t.cases},
               {"comparisons", t.comparisons},
               {"disagreements", t.disagreements},
               {"skipped", t.skipped}};
      skipped += t.skipped;
    }
    q["skipped"] = skipped;
    q["by_check"] = by;
    nlohmann::ordered_json v = nlohmann::ordered_json::object();
    for (const auto& [k, n] : c.variants) v[k] = n;
    q["variants"] = v;
    nlohmann::ordered_json rep = nlohmann::ordered_json::array();
    for (const Finding& f : c.findings) {
      rep.push_back({{"file", f.file.string()},
                     {"index", f.c.index},
                     {"check", f.check},
                     {"faces", f.c.faces.size()},
                     {"faces_before_minimising", f.faces_before}});
    }
    q["reproducers"] = rep;
    classes[c.name] = q;
  }
  j["classes"] = classes;
  return j;
}

std::string SummaryMarkdown(const FuzzResult& r) {
  std::ostringstream s;
  s << "# nusselt-verify fuzz\n\n"
    << "seed " << r.options.seed << ", " << r.options.seconds << " s requested (" << r.seconds
    << " s wall), " << r.options.threads << " thread(s); clip_nef on up to "
    << r.options.nef_fraction * 100 << " % of each worker's time.\n\n"
    << "**" << r.disagreements() << " disagreement(s).**\n\n"
    << "| class | cases | checks | disagreements | clip_nef cases | cases/s |\n"
    << "|---|---:|---:|---:|---:|---:|\n";
  for (const FuzzClassOutcome& c : r.classes) {
    s << "| " << c.name << " | " << c.cases << " | " << c.comparisons << " | " << c.disagreements
      << " | " << c.nef_sampled << " | "
      << (c.seconds > 0 ? static_cast<double>(c.cases) / c.seconds : 0.0) << " |\n";
  }
  s << "\nCases / comparisons / disagreeing cases per check:\n\n| class |";
  for (const CheckSpec& k : AllChecks()) s << " " << k.name << " |";
  s << "\n|---|";
  for (std::size_t i = 0; i < AllChecks().size(); ++i) s << "---:|";
  s << "\n";
  for (const FuzzClassOutcome& c : r.classes) {
    s << "| " << c.name << " |";
    for (const CheckSpec& k : AllChecks()) {
      const auto it = c.by_check.find(k.name);
      if (it == c.by_check.end()) {
        s << " — |";
      } else {
        s << " " << it->second.cases << " / " << it->second.comparisons << " / "
          << it->second.disagreements;
        if (it->second.skipped > 0) s << " (" << it->second.skipped << " partly skipped)";
        s << " |";
      }
    }
    s << "\n";
  }
  for (const FuzzClassOutcome& c : r.classes) {
    for (const auto& [check, tally] : c.by_check) {
      if (tally.sums.empty()) continue;
      const auto pairs = tally.sums.find("pairs");
      s << "\n" << c.name << " / " << check << ":";
      for (const auto& [name, v] : tally.sums) {
        if (name.rfind("ratio_sum:", 0) == 0 && pairs != tally.sums.end() && pairs->second > 0) {
          s << " mean contribution/bound " << name.substr(10) << " " << v / pairs->second << ";";
        } else {
          s << " " << name << " " << v << ";";
        }
      }
      s << "\n";
    }
  }
  bool any = false;
  for (const FuzzClassOutcome& c : r.classes) {
    for (const Finding& f : c.findings) {
      if (!any) s << "\n## Reproducers (`nusselt-verify replay FILE`)\n\n";
      any = true;
      s << "- `" << f.file.string() << "`: " << c.name << " case " << f.c.index << ", check "
        << f.check << ", " << f.c.faces.size() << " face(s) after minimising (" << f.faces_before
        << " before)\n";
    }
  }
  return s.str();
}

}  // namespace nusselt::verify
