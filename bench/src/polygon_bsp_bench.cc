// polygon_bsp_build/<scene>/<choice>: building the 3D polygon BSP (hemisphere/polygon_bsp.h) of a
// real scene, the way ExactScene does (faces cut into convex pieces, rank = face index), with
// each splitter choice of PolygonBspOptions:
//   thin_side     SplitterChoice::kThinSide (the default);
//   scored_sample  SplitterChoice::kScoredSample (the choice of earlier versions).
// Scenes, from the shared scene folder (NUSSELT_SCENES_DIR, cmake/NusseltScenes.cmake):
//   mesh002     veach-bidir/models/Mesh002.obj alone (the glass egg, 7,936 triangles);
//   veach_room  the other eleven meshes of veach-bidir (3,604 triangles).
// Counters: faces, pieces (after the BSP's splits and the decomposition), splits. A missing
// scene folder makes the benchmark report an error instead of a time.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "bench_common.h"
#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/hemisphere/polygon_bsp.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/obj.h"

#ifndef NUSSELT_SCENES_DIR
#define NUSSELT_SCENES_DIR ""
#endif

namespace nusselt::bench {
namespace {

using hemisphere::ScenePolygon;

// The convex pieces of the faces of the given OBJ files of veach-bidir/models (ids and ranks
// count the faces over all files, in order); empty with *error set when a file is missing.
std::vector<ScenePolygon> VeachPieces(const std::vector<int>& meshes, std::string* error) {
  std::vector<ScenePolygon> out;
  int id = 0;
  for (int m : meshes) {
    const std::string name = std::string(m < 10 ? "Mesh00" : "Mesh0") + std::to_string(m) + ".obj";
    const std::string path = std::string(NUSSELT_SCENES_DIR) + "/veach-bidir/models/" + name;
    if (!std::filesystem::exists(path)) {
      *error = "missing " + path;
      return {};
    }
    scene::LoadOptions options;
    options.allow_missing_materials = true;
    const scene::Scene s = scene::LoadObj(path, options);
    for (const scene::Face& f : s.faces) {
      for (std::vector<robust::Vec3>& c : hemisphere::ConvexPieces(f.vertices)) {
        out.push_back(ScenePolygon{std::move(c), id, id});
      }
      ++id;
    }
  }
  return out;
}

void Build(benchmark::State& state, const std::vector<int>& meshes,
           hemisphere::SplitterChoice choice) {
  std::string error;
  const std::vector<ScenePolygon> pieces = VeachPieces(meshes, &error);
  if (!error.empty()) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::size_t out_pieces = 0, splits = 0;
  for ([[maybe_unused]] auto _ : state) {
    const hemisphere::PolygonBsp bsp(pieces, hemisphere::PolygonBspOptions{choice});
    out_pieces = bsp.pieces().size();
    splits = bsp.split_count();
    benchmark::DoNotOptimize(out_pieces);
  }
  state.counters["faces"] = static_cast<double>(pieces.size());
  state.counters["pieces"] = static_cast<double>(out_pieces);
  state.counters["splits"] = static_cast<double>(splits);
}

}  // namespace

void RegisterPolygonBspBenchmarks() {
  const std::vector<int> egg = {2};
  const std::vector<int> room = {0, 1, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  struct Choice {
    const char* name;
    hemisphere::SplitterChoice choice;
  };
  for (const Choice c : {Choice{"thin_side", hemisphere::SplitterChoice::kThinSide},
                         Choice{"scored_sample", hemisphere::SplitterChoice::kScoredSample}}) {
    benchmark::RegisterBenchmark((std::string("polygon_bsp_build/mesh002/") + c.name).c_str(),
                                 [egg, c](benchmark::State& st) { Build(st, egg, c.choice); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("polygon_bsp_build/veach_room/") + c.name).c_str(),
                                 [room, c](benchmark::State& st) { Build(st, room, c.choice); })
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace nusselt::bench
