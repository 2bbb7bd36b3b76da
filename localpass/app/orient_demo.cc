// localpass/app/orient_demo.cc — see orient_demo.h.
#include "orient_demo.h"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "files.h"
#include "png_image.h"
#include "stages.h"

namespace nusselt::app {
namespace {

using robust::Sign;
using robust::Vec3;

constexpr int kFirstColumnI = -kDemoColumns / 2;  // i of column 0
constexpr int kTopRowJ = kDemoRows / 2 - 1;       // j of row 0
constexpr int kCellPixels = 8;                    // image: each cell is an 8 x 8 square
constexpr int kMarginPixels = 12;                 // around and between the two panels

int ColumnI(int column) { return kFirstColumnI + column; }
int RowJ(int row) { return kTopRowJ - row; }

Sign SignOf(double v) { return v > 0 ? Sign::Positive : (v < 0 ? Sign::Negative : Sign::Zero); }
Sign SignOf(int v) { return v > 0 ? Sign::Positive : (v < 0 ? Sign::Negative : Sign::Zero); }

char SignChar(Sign s) { return s == Sign::Positive ? '+' : (s == Sign::Negative ? '-' : '0'); }

void Count(Sign s, SignCounts& counts) {
  if (s == Sign::Positive) ++counts.positive;
  if (s == Sign::Negative) ++counts.negative;
  if (s == Sign::Zero) ++counts.zero;
}

}  // namespace

OrientDemoResult ComputeOrientDemo() {
  OrientDemoResult r;
  // The configuration. x, a, b are short dyadic numbers on the plane z = x - y + 1, so in double
  //   a - x = (12.3125, 12.4375, -0.125),  b - x = (-19.8125, 22.0625, -41.875),
  //   (a - x) x (b - x) = 518.0625 * (-1, 1, 1)   (all exact),
  // and c0 = (0.75, 0.75, 1) lies on that plane too. The cell (i, j) moves c by i and j ulps:
  //   c = (0.75 + i u, 0.75 + j u, 1),  u = 2^-53 = ulp(0.75)   (exact for |i|, |j| <= 2^51),
  // so det(a - x, b - x, c - x) = 518.0625 u (j - i): the exact sign is sign(j - i), zero on the
  // diagonal i = j. c - x, however, is not representable (|c - x| ~ 4 .. 16 has a coarser ulp
  // than c), and the naive evaluation rounds it and the products: its sign map shows what that
  // does to a near-degenerate decision.
  r.x = Vec3(12.375, -3.1875, 16.5625);
  r.a = Vec3(24.6875, 9.25, 16.4375);
  r.b = Vec3(-7.4375, 18.875, -25.3125);
  r.c0 = Vec3(0.75, 0.75, 1.0);
  r.step = 0x1p-53;

  robust::ResetThreadPredicateStats();
  const auto start = std::chrono::steady_clock::now();
  for (int row = 0; row < kDemoRows; ++row) {
    const int j = RowJ(row);
    for (int column = 0; column < kDemoColumns; ++column) {
      const int i = ColumnI(column);
      const Vec3 c(r.c0.x + i * r.step, r.c0.y + j * r.step, r.c0.z);
      r.naive[row][column] = SignOf(robust::internal::OrientNaive(r.x, r.a, r.b, c));
      r.exact[row][column] = robust::Orient(r.x, r.a, r.b, c);
    }
  }
  const auto stop = std::chrono::steady_clock::now();
  r.stats = robust::ThreadPredicateStats();
  r.seconds = std::chrono::duration<double>(stop - start).count();

  for (int row = 0; row < kDemoRows; ++row) {
    for (int column = 0; column < kDemoColumns; ++column) {
      const Sign naive = r.naive[row][column], exact = r.exact[row][column];
      Count(naive, r.naive_counts);
      Count(exact, r.exact_counts);
      if (naive != exact) {
        ++r.naive_wrong;
        if (robust::ToInt(naive) * robust::ToInt(exact) < 0) ++r.naive_opposite;
        if (naive == Sign::Zero) ++r.naive_false_zero;
        if (exact == Sign::Zero) ++r.naive_missed_zero;
      }
      if (exact != SignOf(RowJ(row) - ColumnI(column))) ++r.exact_closed_form_mismatches;
    }
  }
  return r;
}

namespace {

constexpr Rgb8 kPositive{40, 90, 200};   // blue
constexpr Rgb8 kNegative{210, 45, 40};   // red
constexpr Rgb8 kZero{255, 255, 255};     // white
constexpr Rgb8 kBackground{60, 60, 60};  // frame around the panels
constexpr Rgb8 kWrongMark{0, 0, 0};      // dot on naive cells whose sign is wrong

Rgb8 SignColour(Sign s) {
  return s == Sign::Positive ? kPositive : (s == Sign::Negative ? kNegative : kZero);
}

// Left panel naive, right panel exact; a dark dot marks the naive cells that are wrong.
RgbImage RenderImage(const OrientDemoResult& r) {
  const int panel_w = kDemoColumns * kCellPixels, panel_h = kDemoRows * kCellPixels;
  RgbImage image(3 * kMarginPixels + 2 * panel_w, 2 * kMarginPixels + panel_h, kBackground);
  for (int panel = 0; panel < 2; ++panel) {
    const int x0 = kMarginPixels + panel * (panel_w + kMarginPixels), y0 = kMarginPixels;
    for (int row = 0; row < kDemoRows; ++row) {
      for (int column = 0; column < kDemoColumns; ++column) {
        const Sign s = panel == 0 ? r.naive[row][column] : r.exact[row][column];
        const int px = x0 + column * kCellPixels, py = y0 + row * kCellPixels;
        image.FillRect(px, py, kCellPixels, kCellPixels, SignColour(s));
        if (panel == 0 && s != r.exact[row][column]) {
          image.FillRect(px + kCellPixels / 2 - 1, py + kCellPixels / 2 - 1, 2, 2, kWrongMark);
        }
      }
    }
  }
  return image;
}

std::string Coordinates(const Vec3& v) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "(%.17g, %.17g, %.17g)", v.x, v.y, v.z);
  return buffer;
}

double Percent(int part, int whole) { return 100.0 * part / whole; }

void PrintStageRow(const char* name, const robust::StageCounts& s) {
  const auto n = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  std::printf("  %-18s %9llu %9llu %9llu %9llu %9llu %9llu\n", name, n(s.triage), n(s.shortcut),
              n(s.refine), n(s.expansion), n(s.gmp), n(s.total()));
}

void PrintText(const OrientDemoResult& r, const std::string& image_path) {
  const int cells = kDemoColumns * kDemoRows;
  std::printf("nusselt demo: naive double orientation vs exact (the classroom example, in 3D)\n\n");
  std::printf("Orient(x, a, b, c) = sign det(a - x, b - x, c - x), the side of c w.r.t. the\n");
  std::printf("great circle through a and b seen from x. Near-degenerate configuration:\n");
  std::printf("  x = %s\n  a = %s\n  b = %s\n", Coordinates(r.x).c_str(), Coordinates(r.a).c_str(),
              Coordinates(r.b).c_str());
  std::printf("  x, a, b lie exactly on the plane z = x - y + 1, and so does c0 = %s.\n",
              Coordinates(r.c0).c_str());
  std::printf("  Each cell moves c = (0.75 + i u, 0.75 + j u, 1) by ulps, u = 2^-53:\n");
  std::printf("  columns i = %d .. %d (left to right), rows j = %d .. %d (top to bottom).\n",
              ColumnI(0), ColumnI(kDemoColumns - 1), RowJ(0), RowJ(kDemoRows - 1));
  std::printf("  c is on the plane exactly when i = j: the true sign is sign(j - i).\n\n");

  std::printf("  %-*s    %s\n", kDemoColumns, "naive double (OrientNaive)",
              "exact (nusselt::robust::Orient)");
  for (int row = 0; row < kDemoRows; ++row) {
    std::string line = "  ";
    for (int column = 0; column < kDemoColumns; ++column) line += SignChar(r.naive[row][column]);
    line += "    ";
    for (int column = 0; column < kDemoColumns; ++column) line += SignChar(r.exact[row][column]);
    std::printf("%s\n", line.c_str());
  }
  std::printf("  '+' positive, '-' negative, '0' zero (c on the plane)\n\n");

  std::printf("naive double is wrong in %d of %d cells (%.1f%%):\n", r.naive_wrong, cells,
              Percent(r.naive_wrong, cells));
  std::printf("  %d opposite sign, %d zero instead of a sign, %d a sign instead of zero\n",
              r.naive_opposite, r.naive_false_zero, r.naive_missed_zero);
  std::printf("exact agrees with the closed form sign(j - i) in %d of %d cells\n",
              cells - r.exact_closed_form_mismatches, cells);
  std::printf("image: %s (naive left, exact right; blue +, red -, white 0; dots: naive wrong)\n\n",
              image_path.c_str());

  std::printf("predicate stages (calls resolved by each stage, this thread):\n");
  std::printf("  %-18s %9s %9s %9s %9s %9s %9s\n", "predicate", "triage", "shortcut", "refine",
              "expansion", "gmp", "total");
  PrintStageRow("orient", r.stats.orient);
  PrintStageRow("plane_side", r.stats.plane_side);
  PrintStageRow("implicit_side", r.stats.implicit_side);
  PrintStageRow("compare_along_arc", r.stats.compare_along_arc);
  std::printf("\n%d naive and %d exact evaluations in %.2f ms\n", cells, cells, r.seconds * 1e3);
}

nlohmann::ordered_json StageJson(const robust::StageCounts& s) {
  return {{"triage", s.triage},       {"shortcut", s.shortcut}, {"refine", s.refine},
          {"expansion", s.expansion}, {"gmp", s.gmp},           {"total", s.total()}};
}

nlohmann::ordered_json CountsJson(const SignCounts& c) {
  return {{"positive", c.positive}, {"negative", c.negative}, {"zero", c.zero}};
}

nlohmann::ordered_json PointJson(const Vec3& v) { return {v.x, v.y, v.z}; }

void PrintJson(const OrientDemoResult& r, const std::string& image_path) {
  nlohmann::ordered_json j;
  j["demo"] = "orient";
  j["grid"] = {{"columns", kDemoColumns},
               {"rows", kDemoRows},
               {"cells", kDemoColumns * kDemoRows},
               {"i", {ColumnI(0), ColumnI(kDemoColumns - 1)}},
               {"j", {RowJ(kDemoRows - 1), RowJ(0)}}};
  j["points"] = {{"x", PointJson(r.x)},
                 {"a", PointJson(r.a)},
                 {"b", PointJson(r.b)},
                 {"c0", PointJson(r.c0)},
                 {"step", r.step}};
  j["naive"] = CountsJson(r.naive_counts);
  j["exact"] = CountsJson(r.exact_counts);
  j["naive_wrong"] = r.naive_wrong;
  j["naive_opposite_sign"] = r.naive_opposite;
  j["naive_false_zero"] = r.naive_false_zero;
  j["naive_missed_zero"] = r.naive_missed_zero;
  j["exact_matches_closed_form"] = r.exact_closed_form_mismatches == 0;
  j["image"] = image_path;
  j["stages"] = {{"orient", StageJson(r.stats.orient)},
                 {"plane_side", StageJson(r.stats.plane_side)},
                 {"implicit_side", StageJson(r.stats.implicit_side)},
                 {"compare_along_arc", StageJson(r.stats.compare_along_arc)}};
  j["seconds"] = r.seconds;
  std::printf("%s\n", j.dump(2).c_str());
}

}  // namespace

int RunOrientDemo(const OrientDemoOptions& options) {
  // The output is checked (its folder created) before the work, not after.
  CheckOutputDir(options.out_dir);
  const std::string image_path =
      (std::filesystem::path(options.out_dir) / "demo-orient.png").string();
  CheckOutputFile(image_path);
  const OrientDemoResult r = ComputeOrientDemo();

  WritePng(RenderImage(r), image_path);

  if (options.json) {
    PrintJson(r, image_path);
  } else {
    PrintText(r, image_path);
  }
  if (r.exact_closed_form_mismatches != 0) {
    std::fprintf(stderr, "nusselt demo: exact Orient disagrees with the closed form in %d cells\n",
                 r.exact_closed_form_mismatches);
    return 1;
  }
  return 0;
}

}  // namespace nusselt::app
