#pragma once
// False targets: distinct detector tracks ever confirmed farther than the detection radius
// (planar) from every true target. A false alarm that is later retracted still counts; a track
// that is confirmed near a true target and drifts away counts once it is confirmed far from all.
#include <Eigen/Core>
#include <cstdint>
#include <set>
#include <vector>

#include "peral/metrics/detection.hpp"

namespace peral::metrics {

class FalseTargetCounter {
 public:
  /// `truths` may be empty (a world without targets: every confirmed track is false).
  FalseTargetCounter(std::vector<Eigen::Vector3d> truths, double radius)
      : truths_(std::move(truths)), radius_(radius) {}
  /// One targets message (the detector's current tracks).
  void add(const std::vector<TargetObservation>& targets);
  std::size_t count() const { return false_ids_.size(); }
  bool seen_any() const { return messages_ > 0; }

 private:
  std::vector<Eigen::Vector3d> truths_;
  double radius_;
  std::set<std::uint32_t> false_ids_;
  std::size_t messages_{0};
};

}  // namespace peral::metrics
