#pragma once
// TUM trajectory format: one line per pose, "t tx ty tz qx qy qz qw".
#include <string>

#include "peral/metrics/pose_sample.hpp"

namespace peral::metrics {

std::string to_tum(const Trajectory& traj);
/// Write atomically (temp + rename); false with `why` on failure.
bool write_tum(const std::string& path, const Trajectory& traj, std::string* why = nullptr);
/// Parse TUM text; lines starting with '#' are skipped. False with `why` on a bad line.
bool parse_tum(const std::string& text, Trajectory& out, std::string* why = nullptr);

}  // namespace peral::metrics
