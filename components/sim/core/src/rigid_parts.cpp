#include "peral/sim/rigid_parts.hpp"

namespace peral::sim {
namespace {

/// Inertia of one homogeneous part about its own centre, body axes.
Eigen::Vector3d own_inertia(const Part& p) {
  const Eigen::Vector3d& s = p.size;
  const double m = p.mass;
  if (p.shape == PartShape::Box)
    return m / 12.0 *
           Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                           s.x() * s.x() + s.y() * s.y());
  // Solid cylinder of radius r = diameter / 2 and length L = size.z (its own axis).
  const double r = 0.5 * s.x(), L = s.z();
  const double axial = 0.5 * m * r * r, transverse = m * (3 * r * r + L * L) / 12.0;
  if (p.shape == PartShape::CylinderX) return {axial, transverse, transverse};
  if (p.shape == PartShape::CylinderY) return {transverse, axial, transverse};
  return {transverse, transverse, axial};
}

}  // namespace

MassProperties mass_properties(const std::vector<Part>& parts) {
  MassProperties mp;
  for (const auto& p : parts) {
    mp.mass += p.mass;
    mp.com += p.mass * p.centre;
  }
  if (mp.mass <= 0) return MassProperties{};
  mp.com /= mp.mass;
  for (const auto& p : parts) {
    const Eigen::Vector3d d = p.centre - mp.com;
    mp.inertia += own_inertia(p).asDiagonal();
    mp.inertia += p.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return mp;
}

}  // namespace peral::sim
