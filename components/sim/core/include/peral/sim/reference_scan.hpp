#pragma once
// Reference map = what the paper's Leica terrestrial laser scan is: a survey-grade scanner on a
// tripod (FOV, angular step, range limits, range noise and a detection model like the MID360's
// but far more sensitive; parameters: Leica RTC360 datasheet) at stations a surveyor would use,
// voxelized into survey points (one centroid per fine voxel) that carry a category label and
// their height above the local floor. The reference is what the scanner saw, not the world's
// geometry: it cannot see under desks from tripod height (only obliquely from nearby
// stations), the tops of objects above the tripod head, the inside of closed objects, or
// anything behind another surface from every station. `surface_coverage` measures that share.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "peral/util/pcd.hpp"

#include "peral/sim/world.hpp"

namespace peral::sim {

struct ReferenceScanConfig {
  double resolution{0.05};  ///< [m] evaluation voxel size
  double point_resolution{
      0.0};  ///< [m] survey points: one centroid per voxel of this size; <= 0: resolution / 4
  double angular_step_deg{0.0};  ///< [deg] scanner step; <= 0: point_resolution spacing at 8 m
  double elev_min_deg{-60.0};    ///< [deg] RTC360: 300 deg vertical FOV (the tripod hides the rest)
  double elev_max_deg{90.0};     ///< [deg]
  double min_range{0.5};         ///< [m] RTC360: 0.5 m
  double max_range{130.0};       ///< [m] RTC360: 130 m
  double range_noise{0.002};     ///< [m] 1-sigma; RTC360 1.9 mm at 10 m
  /// [m] range of a normal-incidence return at 10 % reflectivity. Detection: received power
  /// rho * cos(incidence) / r^2 against the threshold this sets, the MID360's model (40 m at
  /// 10 %) with 9x the sensitivity (120 m; RTC360: 130 m, reflectivity unstated).
  double range_at_10pct{120.0};
  bool auto_stations{true};       ///< add a grid of stations over the free floor to the world's own
  double station_spacing{4.0};    ///< [m] grid spacing (a surveyor's overlap for 1-10 m rooms)
  double tripod_height{1.5};      ///< [m] scanner head above the floor at grid stations
  double station_clearance{0.4};  ///< [m] free radius a tripod needs around it
  bool surface_coverage{true};    ///< sample the world's surfaces and report the share surveyed
  // Size budget, checked before the scan starts (a world file is outside input: a 200 x 200 m
  // floor at resolution 0.05 ran out of 4 GB after 55 s, a 100 x 100 km one cast grid stations
  // for minutes). Defaults: >= 3x what the shipped worlds need at resolution 0.05.
  double max_grid_stations{1e5};  ///< [stations] grid candidates (floor area / spacing^2)
  double max_rays{2e9};           ///< [rays] stations x azimuth steps x elevation steps
  double max_survey_points{5e7};  ///< [points] surface area / point_resolution^2 (~90 B each)
};

struct ReferenceScanResult {
  std::vector<Eigen::Vector3f>
      voxel_points;                  ///< survey points: centroid of the hits in each fine voxel
  std::vector<std::uint8_t> labels;  ///< per point: mapping::SurveyCategory value
  std::vector<float> heights;  ///< [m] per point: height above the local floor (ramps are floor)
  std::vector<Eigen::Vector3d> stations;  ///< scanner heads used
  std::size_t rays{0};
  std::size_t hits{0};
  std::size_t too_weak{0};  ///< surfaces hit but below the detection threshold (grazing, dark, far)
  double resolution{0};
  double point_resolution{0};
  double surface_surveyed{
      -1.0};  ///< share of the world's surface area within one voxel of a survey point
};

/// What a scan would do, found without casting a survey ray: its stations and steps, the rays,
/// and an estimate of the survey points (2 x surface area / point_resolution^2).
struct ReferenceScanPlan {
  std::vector<Eigen::Vector3d> stations;
  double point_resolution{0};  ///< [m]
  double step{0};              ///< [rad] azimuth and elevation step
  int n_az{0}, n_el{0};
  double rays{0};               ///< stations x n_az x n_el
  double surface_m2{0};         ///< [m^2] the world's triangle area
  double survey_points_est{0};  ///< 2 x surface_m2 / point_resolution^2
};
/// Throws std::runtime_error (naming the world file, the numbers and what to change) when there
/// is no station or the scan is over a budget of `cfg`.
ReferenceScanPlan plan_reference_scan(const World& world, const ReferenceScanConfig& cfg);

/// Throws std::runtime_error when there is no station (none listed and none placeable) or the
/// scan is over a budget (plan_reference_scan).
ReferenceScanResult make_reference_scan(const World& world, const ReferenceScanConfig& cfg,
                                        std::uint64_t seed);
/// Binary PCD (FIELDS x y z, float32), peral::util's one writer (atomic). False with `why` on I/O
/// errors.
using util::write_pcd;
/// Binary PCD with FIELDS x y z label height (float32 each), by the same writer: what the
/// experiments score against (peral::util::read_pcd gives label and height back in `extra`).
bool write_survey_pcd(const std::string& path, const ReferenceScanResult& scan, std::string* why);
/// OctoMap binary tree with every point's voxel marked occupied.
bool write_octomap_bt(const std::string& path, const std::vector<Eigen::Vector3f>& pts,
                      double resolution, std::string* why);

}  // namespace peral::sim
