// Goal planning cost on a lab-sized map: costmap from an OctoMap and A* across it.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <random>

#include "peral/planner/astar_planner.hpp"
#include "peral/planner/costmap_builder.hpp"

using namespace peral::planner;

namespace {
void add_box(octomap::OcTree& t, double x0, double x1, double y0, double y1, double z0, double z1) {
  for (double x = x0 + 0.025; x < x1; x += 0.05)
    for (double y = y0 + 0.025; y < y1; y += 0.05)
      for (double z = z0 + 0.025; z < z1; z += 0.05)
        t.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
}
/// 8 x 6 m lab: floor, walls, 25 random boxes (desks, crates).
const octomap::OcTree& lab() {
  static octomap::OcTree t = [] {
    octomap::OcTree tree(0.05);
    add_box(tree, -4, 4, -3, 3, -0.05, 0.0);
    add_box(tree, -4, 4, -3, -2.9, 0, 1.0), add_box(tree, -4, 4, 2.9, 3, 0, 1.0);
    add_box(tree, -4, -3.9, -3, 3, 0, 1.0), add_box(tree, 3.9, 4, -3, 3, 0, 1.0);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ux(-3.0, 3.0), uy(-2.0, 2.0), us(0.2, 0.8);
    for (int i = 0; i < 25; ++i) {
      const double x = ux(rng), y = uy(rng), s = us(rng);
      add_box(tree, x, x + s, y, y + s, 0, 0.6);
    }
    return tree;
  }();
  return t;
}
}  // namespace

static void BM_CostmapBuild(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(CostmapBuilder::build(lab(), {}));
}
BENCHMARK(BM_CostmapBuild)->Unit(benchmark::kMillisecond);

static void BM_AStarAcrossLab(benchmark::State& st) {
  const Costmap m = CostmapBuilder::build(lab(), {});
  for (auto _ : st) benchmark::DoNotOptimize(AStarPlanner::plan(m, {-3.5, -2.5}, {3.5, 2.5}));
  st.counters["cells"] = m.width() * m.height();
}
BENCHMARK(BM_AStarAcrossLab)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
