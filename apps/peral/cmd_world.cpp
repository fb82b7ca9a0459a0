// world: inspect simulated worlds — reference scan (PCD + OctoMap .bt), top-down preview PNG,
// summary. Worlds are given as a path or a name in config/worlds (lab, corridor, tactical).
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "peral/sim/platform_specs.hpp"
#include "peral/sim/reference_scan.hpp"
#include "peral/sim/world.hpp"
#include "peral/sim/world_preview.hpp"

namespace peral::cli {
namespace {

namespace fs = std::filesystem;

struct WorldArgs {
  std::string world;
  std::string out;
  double resolution{0.05};
  double step_deg{0.0};
  double station_spacing{4.0};
  double tripod_height{1.5};
  bool world_stations_only{false};
  double pixel{0.02};
  std::uint64_t seed{1};
  bool primitives{false};
  std::string platform{"all"};
};

/// Load or print a clear error (exit code 2).
bool load(const std::string& name, sim::World& w) {
  const std::string path = sim::World::resolve(name);
  if (path.empty()) {
    std::cerr << "peral world: world '" << name
              << "' not found (give a path or one of the names in " << PERAL_SOURCE_DIR
              << "/config/worlds)\n";
    return false;
  }
  try {
    w = sim::World::load(path);
  } catch (const sim::WorldError& e) {
    std::cerr << "peral world: " << e.what() << "\n";
    return false;
  }
  return true;
}

int reference(const WorldArgs& a) {
  sim::World w;
  if (!load(a.world, w)) return 2;
  if (!(a.resolution > 0)) {
    std::cerr << "peral world reference: --resolution must be > 0\n";
    return 2;
  }
  sim::ReferenceScanConfig cfg;
  cfg.resolution = a.resolution;
  cfg.angular_step_deg = a.step_deg;
  cfg.station_spacing = a.station_spacing;
  cfg.tripod_height = a.tripod_height;
  cfg.auto_stations = !a.world_stations_only;
  if (!(cfg.station_spacing > 0) || !(cfg.tripod_height > 0)) {
    std::cerr << "peral world reference: --station-spacing and --tripod-height must be > 0\n";
    return 2;
  }
  sim::ReferenceScanResult res;
  try {
    res = sim::make_reference_scan(w, cfg, a.seed);
  } catch (const std::exception& e) {
    std::cerr << "peral world reference: " << e.what() << "\n";
    return 2;
  }
  // --out x.pcd or x.bt: both files are written, side by side.
  fs::path out(a.out);
  const std::string ext = out.extension().string();
  if (ext != ".pcd" && ext != ".bt") out += ".pcd";
  const fs::path pcd = fs::path(out).replace_extension(".pcd"),
                 bt = fs::path(out).replace_extension(".bt");
  std::string why;
  if (!sim::write_survey_pcd(pcd.string(), res, &why) ||
      !sim::write_octomap_bt(bt.string(), res.voxel_points, cfg.resolution, &why)) {
    std::cerr << "peral world reference: " << why << "\n";
    return 1;
  }
  std::cout << "reference survey of '" << w.name << "': " << res.stations.size() << " stations ("
            << w.stations.size() << " from the world, " << res.stations.size() - w.stations.size()
            << " on a " << cfg.station_spacing << " m grid), " << res.rays << " rays, " << res.hits
            << " returns, " << res.too_weak << " too weak -> " << res.voxel_points.size()
            << " survey points at " << res.point_resolution << " m\n";
  if (res.surface_surveyed >= 0)
    std::cout << "  it saw " << 100.0 * res.surface_surveyed
              << " % of the world's surface area (within " << cfg.resolution
              << " m); the rest is under furniture, above the tripod, inside or behind objects\n";
  std::cout << "  " << pcd.string() << " (x y z label height)\n  " << bt.string() << "\n";
  return 0;
}

int preview(const WorldArgs& a) {
  sim::World w;
  if (!load(a.world, w)) return 2;
  sim::PreviewConfig cfg;
  cfg.pixel = a.pixel;
  std::string why;
  if (!sim::write_world_preview(w, a.out, cfg, &why)) {
    std::cerr << "peral world preview: " << why << "\n";
    return 1;
  }
  std::cout << "preview of '" << w.name << "' -> " << a.out
            << " (grey floor, height colours, red = stations, green = start, orange = ramps, "
               "magenta = dummy)\n";
  return 0;
}

int info(const WorldArgs& a) {
  sim::World w;
  if (!load(a.world, w)) return 2;
  const auto& f = w.floor_extent;
  std::cout << "world " << w.name << " (" << w.source << ")\n"
            << "  floor x [" << f.min().x() << ", " << f.max().x() << "] y [" << f.min().y() << ", "
            << f.max().y() << "] m, ceiling ";
  if (w.ceiling_height > 0)
    std::cout << w.ceiling_height << " m\n";
  else
    std::cout << "open\n";
  std::cout << "  triangles " << w.mesh.size() << ", stations " << w.stations.size() << "\n";
  try {  // what `peral world reference` would do at its defaults, and whether the budget allows it
    const sim::ReferenceScanConfig cfg;
    const auto p = sim::plan_reference_scan(w, cfg);
    std::cout << "  reference scan at " << cfg.resolution << " m: " << p.stations.size()
              << " stations, " << p.rays << " rays (budget " << cfg.max_rays << "), ~"
              << p.survey_points_est << " survey points (budget " << cfg.max_survey_points << "), "
              << p.surface_m2 << " m^2 of surface\n";
  } catch (const std::exception& e) {
    std::cout << "  reference scan at the defaults: refused: " << e.what() << "\n";
  }
  std::cout << "  start [" << w.start.x << ", " << w.start.y << ", " << w.start.yaw * 180 / M_PI
            << " deg]\n";
  for (const auto& r : w.ramps)
    std::cout << "  ramp at [" << r.foot.x << ", " << r.foot.y << "] " << r.angle * 180 / M_PI
              << " deg, " << r.length << " m\n";
  if (w.dummy)
    std::cout << "  dummy centroid [" << w.dummy->centroid.transpose() << "] extent ["
              << w.dummy->extent.transpose() << "] yaw " << w.dummy->pose.yaw * 180 / M_PI
              << " deg\n";
  // Platforms at rest: LiDAR optical-centre height and the floor disk its lower FOV edge (-7 deg)
  // cannot see, measured from the LiDAR's foot point (min / max over azimuth).
  for (const char* name : {"sphere", "wheeled", "static_tilt", "rotating"}) {
    if (a.platform != "all" && a.platform != name) continue;
    sim::PlatformKind k{};
    sim::parse_platform_kind(name, k);
    const auto cfg = sim::platform_defaults(k);
    const auto b = sim::floor_blind_radius(cfg, -7.0);
    std::printf("  platform %-11s LiDAR %.3f m above the floor, floor blind radius %.2f", name,
                sim::lidar_height_at_rest(cfg), b.min);
    if (b.max > b.min + 1e-3) {
      if (std::isfinite(b.max))
        std::printf("..%.2f", b.max);
      else
        std::printf("..inf (upward half)");
    }
    std::printf(" m");
    if (k == sim::PlatformKind::Rotating) {
      double lo = b.min;
      for (int i = 1; i < 36; ++i)
        lo = std::min(lo, sim::floor_blind_radius(cfg, -7.0, i * M_PI / 18).min);
      std::printf(" (mount at 0; over a revolution %.2f m)", lo);
    }
    std::printf("\n");
  }
  std::array<int, sim::kCategoryCount> per_cat{};
  for (const auto& p : w.primitives) ++per_cat[static_cast<std::size_t>(p.category)];
  std::cout << "  primitives " << w.primitives.size() << ":";
  for (int c = 0; c < sim::kCategoryCount; ++c)
    std::cout << " " << sim::to_string(sim::Category(c)) << " " << per_cat[c];
  std::cout << "\n";
  if (a.primitives) {
    std::cout << "  id  type            name                 category    material       refl  "
                 "bounds min -> max [m]\n";
    for (const auto& p : w.primitives) {
      const auto& b = p.bounds;
      std::printf("  %-3u %-15s %-20s %-11s %-14s %.2f  [%.2f %.2f %.2f] -> [%.2f %.2f %.2f]\n",
                  p.id, p.type.c_str(), p.name.c_str(),
                  std::string(sim::to_string(p.category)).c_str(),
                  std::string(sim::to_string(p.material)).c_str(), p.reflectivity, b.min().x(),
                  b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z());
    }
  }
  return 0;
}

void add_world(CLI::App& app, Exit& exit) {
  auto* world = app.add_subcommand("world", "Simulated worlds: reference scan, preview, info");
  world->require_subcommand(1);
  auto args = std::make_shared<WorldArgs>();

  auto* ref = world->add_subcommand(
      "reference", "Terrestrial reference scan from the world's stations (PCD + .bt)");
  ref->add_option("world", args->world, "World name or YAML path")->required();
  ref->add_option("--out", args->out, "Output file (.pcd or .bt; both are written)")->required();
  ref->add_option("--resolution", args->resolution, "Voxel size [m] (= map evaluation resolution)");
  ref->add_option("--step", args->step_deg,
                  "Scanner angular step [deg] (default: from the resolution)");
  ref->add_option("--seed", args->seed, "Noise seed");
  ref->add_option("--station-spacing", args->station_spacing,
                  "Grid of extra stations over the free floor [m]");
  ref->add_option("--tripod-height", args->tripod_height,
                  "Scanner head height at grid stations [m]");
  ref->add_flag("--world-stations-only", args->world_stations_only,
                "Only the world file's stations, no grid");
  ref->callback([args, &exit] { exit.code = reference(*args); });

  auto* pv =
      world->add_subcommand("preview", "Top-down PNG: heights, stations, start, ramps, dummy");
  pv->add_option("world", args->world, "World name or YAML path")->required();
  pv->add_option("--out", args->out, "Output PNG")->required();
  pv->add_option("--pixel", args->pixel, "Pixel size [m]");
  pv->callback([args, &exit] { exit.code = preview(*args); });

  auto* in = world->add_subcommand("info", "Print a world's summary");
  in->add_option("world", args->world, "World name or YAML path")->required();
  in->add_option("--platform", args->platform,
                 "sphere | wheeled | static_tilt | rotating | all: LiDAR height, blind radius")
      ->check(CLI::IsMember({"all", "sphere", "wheeled", "static_tilt", "rotating"}));
  in->add_flag("--primitives", args->primitives,
               "List every primitive: id, type, name, category, material, reflectivity, bounds");
  in->callback([args, &exit] { exit.code = info(*args); });
}

}  // namespace

PERAL_CLI_COMMAND(add_world)

}  // namespace peral::cli
