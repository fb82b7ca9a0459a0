#pragma once
// A rigid body built from parts (boxes and cylinders with masses and positions): mass, centre of
// mass and inertia about it. The platforms' masses, COM offsets and inertias are computed from
// their part lists (platform_specs.cpp, components/sim/PLATFORMS.md) instead of being free numbers.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace peral::sim {

enum class PartShape {
  Box,
  CylinderX,
  CylinderY,
  CylinderZ
};  ///< cylinder axis along the body axis

struct Part {
  std::string name;
  double mass{0};                                   ///< [kg]
  Eigen::Vector3d centre{Eigen::Vector3d::Zero()};  ///< [m] body frame (x forward, z up)
  Eigen::Vector3d size{
      Eigen::Vector3d::Zero()};  ///< [m] box extents; cylinder: diameter, diameter, length
  PartShape shape{PartShape::Box};
};

struct MassProperties {
  double mass{0};                                    ///< [kg]
  Eigen::Vector3d com{Eigen::Vector3d::Zero()};      ///< [m]
  Eigen::Matrix3d inertia{Eigen::Matrix3d::Zero()};  ///< [kg m^2] about the COM, body axes
};

/// Solid homogeneous parts (parallel-axis theorem). Empty list or zero mass: all zeros.
MassProperties mass_properties(const std::vector<Part>& parts);

}  // namespace peral::sim
