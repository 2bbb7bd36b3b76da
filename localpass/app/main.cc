// localpass/app/main.cc — the `nusselt` command line.
//
//   nusselt demo [--out DIR] [--json]   naive vs exact orientation on a near-degenerate grid
//   nusselt irradiance (SCENE | --builtin NAME) --points POINTS.json [--tolerance T] [...]
//                                       irradiance at points (irradiance_command.h)
//   nusselt info (SCENE | --builtin NAME) [--json] [octree and scene options]
//                                       octree statistics (info_command.h)
//   nusselt radiosity (SCENE | --builtin NAME) --out SOLUTION.json [--threads N] [...]
//                                       the coarse global pass (info_command.h)
//   nusselt export (SCENE | --builtin NAME) --out DIR [--force] [--name NAME] [scene options]
//                                       the scene as OBJ + MTL and Mitsuba XML (export_command.h)
//   nusselt render (SCENE | --builtin NAME) --out PREFIX [...]   render a frame (render_command.h)
//   nusselt merge PREFIX.tile*                                   join --tile bands
//   nusselt --version | --help
// Scene options (scene_args.h): --two-sided, --emitter MATERIAL=R,G,B, --allow-non-planar,
// --allow-missing-materials, --planarity-tolerance T.
//
// Exit status (command_line.h, README): 0 success; 1 bad input or a failed check; 2 usage.
#include <string>

#include <CLI/CLI.hpp>

#include "command_line.h"
#include "export_command.h"
#include "info_command.h"
#include "irradiance_command.h"
#include "lit_octree.h"
#include "orient_demo.h"
#include "radiosity_command.h"
#include "render_command.h"
#include "scene_args.h"

#ifndef NUSSELT_VERSION
#define NUSSELT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"nusselt: exact and error-bounded local illumination on robust spherical geometry",
               "nusselt"};
  app.set_version_flag("--version", std::string("nusselt ") + NUSSELT_VERSION);
  app.require_subcommand(1);

  nusselt::app::OrientDemoOptions demo;
  CLI::App* demo_command = app.add_subcommand(
      "demo",
      "Naive double vs exact orientation on a near-degenerate grid of ulp steps; "
      "writes demo-orient.png");
  demo_command
      ->add_option("--out", demo.out_dir,
                   "Folder for demo-orient.png (created if missing; an existing demo-orient.png is "
                   "replaced)")
      ->type_name("DIR")
      ->capture_default_str();
  demo_command->add_flag("--json", demo.json, "Print the summary as one JSON object");

  nusselt::app::IrradianceCommandOptions irr;
  CLI::App* irr_command = app.add_subcommand(
      "irradiance",
      "Irradiance H (paper eq. 4) at points: the exact or error-bounded local pass over the "
      "octree, or by brute force over all faces (--brute-force, the reference); prints one JSON "
      "object {\"points\":[{\"H\":[r,g,b],\"covered\":c,\"patches_projected\":k,...},...],"
      "\"seconds_per_point\":s,...} (irradiance_command.h)");
  nusselt::app::AddSceneArguments(irr_command, &irr.scene_args);
  irr_command
      ->add_option("--points", irr.points,
                   "JSON array of points [{\"p\":[x,y,z],\"n\":[nx,ny,nz]}, ...] "
                   "(n need not be unit length; render's PREFIX.points.json is read too)")
      ->required()
      ->type_name("POINTS.json");
  irr_command->add_option("--tolerance", irr.tolerance,
                          "0 (default): exact pass over the octree (paper fig. 4); > 0: "
                          "error-bounded pass (fig. 6). Not with --brute-force");
  irr_command->add_option("--bound", irr.bound, "Voxel bound: eq7, eq8 or conservative (default)")
      ->check(CLI::IsMember({"eq7", "eq8", "conservative"}));
  irr_command->add_option("--stop", irr.stop, "Stop rule: paper (eq. 10) or guaranteed (default)")
      ->check(CLI::IsMember({"paper", "guaranteed"}));
  irr_command
      ->add_option("--solution", irr.solution,
                   "Global pass solution (nusselt radiosity), checked against the scene and the "
                   "octree parameters")
      ->type_name("SOLUTION.json");
  irr_command->add_flag("--direct", irr.direct,
                        "Radiosity B of every face is its emission (MTL Ke) on its front side and "
                        "0 on its back (no global pass); without --direct and --solution the "
                        "global pass runs first");
  irr_command->add_flag("--brute-force", irr.brute_force,
                        "Gather by brute force over all faces (the reference; slow)");
  irr_command->add_option("--threads", irr.threads, "Global pass threads (0: all hardware threads)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  nusselt::app::AddOctreeArguments(irr_command, &irr.octree);
  irr_command->add_flag("--fragments", irr.fragments,
                        "List each point's visible faces (face, front, solid_angle, form_factor); "
                        "with --brute-force");
  irr_command->add_flag("--cull-backfaces", irr.cull_backfaces,
                        "Drop faces seen from behind instead of letting them occlude (valid for "
                        "closed solids only); with --brute-force");

  nusselt::app::ExportCommandOptions exp;
  CLI::App* export_command = nusselt::app::AddExportCommand(&app, &exp);

  nusselt::app::InfoCommandOptions info;
  CLI::App* info_command = app.add_subcommand(
      "info",
      "Scene, patch and octree statistics (polygons, patches, voxels, leaves, depth, "
      "emitters)");
  nusselt::app::AddSceneArgs(info_command, &info.scene);
  info_command->add_flag("--json", info.json, "Print one JSON object");

  nusselt::app::RadiosityCommandOptions rad;
  CLI::App* rad_command =
      app.add_subcommand("radiosity",
                         "Coarse global pass: RGB radiosity per patch by exact form factors and "
                         "Gauss-Seidel; writes SOLUTION.json and prints a JSON summary");
  nusselt::app::AddSceneArgs(rad_command, &rad.scene);
  rad_command->add_option("--out", rad.out, "The solution file to write")
      ->required()
      ->type_name("SOLUTION.json");
  rad_command->add_option("--threads", rad.threads, "Threads for the form factors (0: all cores)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  rad_command->add_option("--tolerance", rad.tolerance, "Relative residual to stop at")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  rad_command
      ->add_option("--preview", rad.preview,
                   "Also write a flat-shaded picture of the patch solution")
      ->type_name("FILE.png");

  nusselt::app::RenderCommandOptions ren;
  CLI::App* ren_command = app.add_subcommand(
      "render",
      "Render a scene: per pixel the visible point x, its irradiance H(x) from the octree (exact "
      "pass, or error-bounded with --tolerance), B = E + rho H; writes PREFIX.png, .pfm, "
      ".irradiance.pfm, .patches.png, .json (render_command.h)");
  nusselt::app::AddSceneArguments(ren_command, &ren.scene_args);
  ren_command->add_option("--out", ren.out, "Prefix of the output files (its folder must exist)")
      ->required()
      ->type_name("PREFIX");
  ren_command->add_option("--width", ren.width, "Image width (default: the scene camera's, or 160)")
      ->check(CLI::PositiveNumber);
  ren_command->add_option("--height", ren.height, "Image height (default: from the aspect ratio)")
      ->check(CLI::PositiveNumber);
  ren_command->add_option("--spp", ren.spp, "Stratified samples per pixel (1: pixel centres)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  ren_command
      ->add_option("--tolerance", ren.tolerance,
                   "0: exact pass (paper fig. 4); > 0: error-bounded pass (fig. 6)")
      ->capture_default_str();
  ren_command->add_option("--bound", ren.bound, "Voxel bound: eq7, eq8 or conservative")
      ->check(CLI::IsMember({"eq7", "eq8", "conservative"}))
      ->capture_default_str();
  ren_command->add_option("--stop", ren.stop, "Stop rule: paper (eq. 10) or guaranteed")
      ->check(CLI::IsMember({"paper", "guaranteed"}))
      ->capture_default_str();
  ren_command->add_option("--solution", ren.solution, "Global pass solution (nusselt radiosity)")
      ->type_name("SOLUTION.json");
  ren_command->add_flag("--direct", ren.direct,
                        "Gather the emission only (B = E on emitters, no global pass)");
  ren_command->add_flag("--brute-force", ren.brute_force,
                        "Gather by brute force over all faces (the reference; slow)");
  ren_command->add_option("--threads", ren.threads, "Threads (0: all hardware threads)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  ren_command->add_option("--camera", ren.camera, "Override the scene's camera (fov in degrees)")
      ->type_name("ex,ey,ez,lx,ly,lz,ux,uy,uz,fov");
  ren_command
      ->add_option("--tile", ren.tile,
                   "Render band K of N only, into PREFIX.tileKofN.json (nusselt merge)")
      ->type_name("K/N");
  ren_command->add_option("--exposure", ren.exposure, "PNG exposure in stops (L = B / pi * 2^EV)")
      ->capture_default_str();
  ren_command->add_flag("--write-points", ren.write_points,
                        "Also write PREFIX.points.json (x, N, H of every sample)");
  nusselt::app::AddOctreeArguments(ren_command, &ren.octree);

  nusselt::app::MergeCommandOptions merge;
  CLI::App* merge_command = app.add_subcommand(
      "merge", "Join the bands of `nusselt render --tile K/N` into the outputs of one render");
  merge_command->add_option("tiles", merge.tiles, "The N tile files PREFIX.tileKofN.json")
      ->required()
      ->type_name("TILE.json...");
  merge_command->add_option("--out", merge.out, "Prefix of the outputs (default: the tiles')")
      ->type_name("PREFIX");

  if (const auto status = nusselt::app::ParseCommandLine(app, argc, argv)) return *status;
  return nusselt::app::RunCommand(app, [&] {
    if (*demo_command) return nusselt::app::RunOrientDemo(demo);
    if (*irr_command) return nusselt::app::RunIrradiance(irr);
    if (*info_command) return nusselt::app::RunInfo(info);
    if (*rad_command) return nusselt::app::RunRadiosity(rad);
    if (*export_command) return nusselt::app::RunExport(exp);
    if (*ren_command) return nusselt::app::RunRender(ren);
    if (*merge_command) return nusselt::app::RunMerge(merge);
    return nusselt::app::kExitSuccess;
  });
}
