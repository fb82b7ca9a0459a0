// map: offline map metrics for maps from anywhere (.bt/.ot OctoMap or PCD).
//   peral map completeness MAP REFERENCE [--resolution R] [--near-ground-max 0.3] [--floor-height
//   0]
// C = |V_ref ∩ V_map| / |V_ref| over occupied voxels keyed at R (OctoMap keys). Without
// --resolution the resolution of whichever file is an octree is used (the map's first).
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "peral/mapping/completeness_evaluator.hpp"
#include "peral/mapping/map_files.hpp"

namespace peral::cli {
namespace {

struct MapArgs {
  std::string map, reference;
  double resolution{0.0};
  double near_ground_max{0.3};
  double floor_height{0.0};
};

int completeness(const MapArgs& a) {
  using namespace peral::mapping;
  double res = a.resolution;
  if (res < 0) {
    std::cerr << "peral map completeness: --resolution must be > 0\n";
    return 2;
  }
  // Native resolution of an octree input, read once to choose the evaluation resolution.
  if (res == 0) {
    for (const auto* path : {&a.map, &a.reference}) {
      if (classify_map_file(*path) != MapFileKind::Octree) continue;
      std::string why;
      auto t = read_octree(*path, &why);
      if (!t) {
        std::cerr << "peral map completeness: " << why << "\n";
        return 2;
      }
      res = t->getResolution();
      break;
    }
    if (res == 0) {
      for (const auto* path : {&a.map, &a.reference}) {
        const auto k = classify_map_file(*path);
        if (k == MapFileKind::Pcd) continue;
        std::cerr << "peral map completeness: " << load_voxel_set(*path, 0.05).error << "\n";
        return 2;
      }
      std::cerr << "peral map completeness: both files are point clouds; give --resolution\n";
      return 2;
    }
  }
  const auto ref = load_voxel_set(a.reference, res);
  if (!ref.ok) {
    std::cerr << "peral map completeness: reference: " << ref.error << "\n";
    return 2;
  }
  const auto map = load_voxel_set(a.map, res);
  if (!map.ok) {
    std::cerr << "peral map completeness: map: " << map.error << "\n";
    return 2;
  }
  const CompletenessEvaluator ev(ref.voxels, {a.floor_height, a.near_ground_max});
  const auto r = ev.evaluate(map.voxels);
  if (!r.ok) {
    std::cerr << "peral map completeness: " << r.error << "\n";
    return 2;
  }
  std::printf("resolution_m: %.4f\n", r.resolution);
  std::printf("reference_voxels: %zu\n", r.reference_voxels);
  std::printf("map_voxels: %zu\n", r.estimate_voxels);
  std::printf("matched_voxels: %zu\n", r.matched_voxels);
  std::printf("completeness: %.6f\n", r.completeness);
  std::printf("near_ground_band_m: [%.3f, %.3f]\n", a.floor_height,
              a.floor_height + a.near_ground_max);
  std::printf("reference_voxels_near_ground: %zu\n", r.reference_near_ground);
  std::printf("matched_voxels_near_ground: %zu\n", r.matched_near_ground);
  std::printf("completeness_near_ground: %.6f\n", r.completeness_near_ground);
  if (ref.non_finite + map.non_finite > 0)
    std::printf("non_finite_points_skipped: %zu\n", ref.non_finite + map.non_finite);
  return 0;
}

void add_map(CLI::App& app, Exit& exit) {
  auto* m = app.add_subcommand(
      "map", "Map tools: completeness of any .bt/.ot/PCD map against a reference");
  m->require_subcommand(1);
  auto args = std::make_shared<MapArgs>();
  auto* c = m->add_subcommand(
      "completeness", "C = |V_ref ∩ V_map| / |V_ref| over occupied voxels (also near-ground band)");
  c->add_option("MAP", args->map, "Map to score (.bt, .ot or .pcd)")->required();
  c->add_option("REFERENCE", args->reference, "Reference map (.bt, .ot or .pcd)")->required();
  c->add_option("--resolution", args->resolution,
                "Evaluation resolution [m] (default: the octree file's)");
  c->add_option("--near-ground-max", args->near_ground_max,
                "Top of the near-ground band above the floor [m]");
  c->add_option("--floor-height", args->floor_height, "World z of the floor [m]");
  c->callback([args, &exit] { exit.code = completeness(*args); });
}
PERAL_CLI_COMMAND(add_map)

}  // namespace
}  // namespace peral::cli
