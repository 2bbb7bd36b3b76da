// bench/src/curves/curves_command.h — `nusselt-bench curves`: the paper's tolerance curves
// (figure 7) beside a Monte Carlo gather at equal time, the bound study of §5 and the scaling of
// the local pass, as tables, plots and a report.
//
//   nusselt-bench curves [SCENE | --builtin living-room] [--width W --height H]
//                        [--tolerances 0.01,0.02,0.05,0.1,0.2,0.3,0.5]
//                        [--methods eq7:paper,eq8:paper,conservative:paper,conservative:guaranteed]
//                        [--mc-rays 4,16,64,256,1024,4096] [--max-patch-size S]
//                        [--energy-threshold E] [--threads N]
//                        --out DIR [--quick]
//                        [--no-report] [--no-microbench]
//
// ## What it computes
//
// One global solution (octree/radiosity.h on the octree of the default OctreeParams but
// --max-patch-size and --energy-threshold, then Octree::Rebuilt on it), one set of primary hits
// (localpass::Render: pixel centres, one sample per pixel), then on those hits: the exact pass
// (fig. 4) once; the error-bounded pass (fig. 6, localpass/bounded_gather.h) for every method
// BOUND:STOP and tolerance; the Monte Carlo gather (monte_carlo.h) for every ray count. Errors are
// per pixel, relative to the exact image B where it is > 0 (error_stats.h). The bound study gathers
// exactly at every `stride`-th pixel with the per-voxel contributions and divides each projected
// leaf's contribution C(x, v) by its bound of each kind (octree::VoxelBound). The scaling study
// rebuilds the scene at other patch sizes (the patch lattice is dyadic, octree.h: each halving of
// the size multiplies the patch count by up to 4) and times the exact and the
// conservative:guaranteed tolerance-0.2 passes on a small image.
//
// ## Files written into DIR (created when missing; each written atomically)
//
//   curves.csv, curves.json    one row per method and tolerance (error_stats.h: CurveRow)
//   error_vs_time.csv          Monte Carlo per ray count and every error-bounded run (TimeRow)
//   bound_ratios.csv           bound,ratio: C(x, v) / bound per projected leaf (bound study)
//   scaling.csv                max_patch_size,patches,pass,seconds_per_pixel,patches_projected_mean
//   error_maps/BOUND_STOP.png  per-pixel relative error at the tolerance nearest 0.2 (heat map),
//                              and monte-carlo_N.png for the largest N
//   exact.png                  the exact image (tone-mapped, exposure 0)
//   run.json                   the settings, the scene and octree figures, the machine's build
//                              (compiler, flags), the command line, the wall time of each stage
//                              (stages) and of each kind of stage (stage_groups); the last line
//                              on stdout says the same ("stages: global pass 12.3 s, ...")
//   microbench.json            a short Google Benchmark run of the predicates and the clipper
//   report.md and *.png        bench/report/report.py on the files above (skipped with
//                              --no-report, or when /usr/bin/python3 cannot run it: then the
//                              command says so and exits 1)
//
// --quick, for CI (under 3 minutes on 2 cores, every file of the full report): 12 x 9 pixels,
// tolerances 0.1,0.2,0.5, a sparser bound study (every 5th pixel), rays 16,64,...,65536 (Monte
// Carlo frames of 108 pixels are cheap, and the equal-time comparison should interpolate, not
// extrapolate: their times must reach the error-bounded pass's, slow per pixel), and a
// COARSER OCTREE: 4 times the default patch size and 16 times the default energy threshold
// (living room: 1,406 patches in 17 voxels instead of 2,970 in 449). The global pass is one exact
// gather per patch side, so its cost is the patch count times a gather: it dominates small runs,
// and the patch size alone cannot bring it down (the room's 1,245 faces are patches of their own,
// and the octree's voxel cuts split them further). The scaling study has two sizes: the run's
// and twice it (one more global pass, cheaper than the first). run.json and report.md state the
// octree used. Options given explicitly win.
//
// Exit status: 0 done; 1 bad input (unreadable scene, output folder not writable) or the report
// failed; 2 usage (unknown option, malformed list, a tolerance < 0, an unknown method, a ray count
// that is not a square).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace nusselt::bench {

struct CurvesOptions {
  std::string scene;                 // a scene file for scene::LoadScene; empty: --builtin
  std::string builtin;               // --builtin NAME (default living-room when no SCENE)
  int width = 0, height = 0;         // 0: 160 x 120 (quick: 12 x 9)
  std::vector<double> tolerances;    // empty: the defaults above (quick: 0.1, 0.2, 0.5)
  std::vector<std::string> methods;  // BOUND:STOP; empty: the four above
  std::vector<int> mc_rays;          // squares; empty: 4 ... 4096 (quick: 16 ... 65536)
  double max_patch_size = 0.0;       // 0: OctreeParams' default (quick: 4 times that)
  double energy_threshold = 0.0;     // 0: OctreeParams' default (quick: 16 times that)
  int threads = 0;                   // 0: std::thread::hardware_concurrency()
  std::string out;                   // DIR
  bool quick = false;
  bool report = true;        // run bench/report/report.py
  bool microbench = true;    // write microbench.json
  std::string command_line;  // for run.json and the report
  // Writes the micro-benchmark JSON to the given path (bench_main.cc); returns 0 on success.
  std::function<int(const std::string& json_path, bool quick)> run_microbench;
};

// Parses argv (argv[0] is "curves") into *o. Returns -1 to go on, else the exit status (0 after
// --help, 2 for a usage error, with the message printed).
int ParseCurvesArgs(int argc, char** argv, CurvesOptions* o);

// Runs the whole study; returns the exit status. Throws nusselt::Error for bad input.
int RunCurves(const CurvesOptions& o);

}  // namespace nusselt::bench
