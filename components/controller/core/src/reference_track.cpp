#include "peral/controller/reference_track.hpp"

#include <algorithm>
#include <cmath>

namespace peral::controller {

bool ReferenceTrack::load(std::vector<RefSample> samples, std::string* why) {
  auto fail = [why](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (samples.size() < 2)
    return fail("reference needs at least 2 samples, got " + std::to_string(samples.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (!all_finite(s.t, s.x, s.y, s.yaw, s.v, s.w))
      return fail("reference sample " + std::to_string(i) + " has a non-finite field");
    if (std::abs(s.x) > 1e5 || std::abs(s.y) > 1e5 || std::abs(s.v) > 100.0 ||
        std::abs(s.w) > 1000.0)
      return fail("reference sample " + std::to_string(i) + " is out of range");
    if (i > 0 && !(s.t > samples[i - 1].t))
      return fail("reference sample times must increase strictly (sample " + std::to_string(i) +
                  ")");
  }
  s_ = std::move(samples);
  return true;
}

RefSample ReferenceTrack::at(double t) const {
  if (s_.empty()) return {};
  if (!(t > s_.front().t)) {
    RefSample r = s_.front();
    r.t = t;
    r.v = r.w = 0.0;
    return r;
  }
  if (t >= s_.back().t) {
    RefSample r = s_.back();
    r.t = t;
    r.v = r.w = 0.0;
    return r;
  }
  auto it = std::upper_bound(s_.begin(), s_.end(), t,
                             [](double v, const RefSample& s) { return v < s.t; });
  const RefSample& b = *it;
  const RefSample& a = *(it - 1);
  const double f = (t - a.t) / (b.t - a.t);
  RefSample r;
  r.t = t;
  r.x = a.x + f * (b.x - a.x);
  r.y = a.y + f * (b.y - a.y);
  r.yaw = wrap_angle(a.yaw + f * wrap_angle(b.yaw - a.yaw));
  r.v = a.v + f * (b.v - a.v);
  r.w = a.w + f * (b.w - a.w);
  return r;
}

double ReferenceTrack::curvature(double t) const {
  const RefSample r = at(t);
  return std::abs(r.v) > 1e-3 ? r.w / r.v : 0.0;
}

}  // namespace peral::controller
