#include "peral/planner/astar_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <sstream>

namespace peral::planner {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::StartOutside:
      return "start outside map";
    case PlanStatus::GoalOutside:
      return "goal outside map";
    case PlanStatus::GoalBlocked:
      return "goal blocked";
    case PlanStatus::StartBlocked:
      return "start blocked";
    case PlanStatus::Unreachable:
      return "unreachable";
  }
  return "?";
}

namespace {

struct Node {
  float f;
  std::int32_t idx;
  bool operator>(const Node& o) const { return f > o.f; }
};

/// A cell may be entered if it is not lethal and either clear of the inflation band, or (escape
/// from a start inside the band) no closer to obstacles than `from`.
bool enterable(const Costmap& m, int i, int j, double from_dist, bool from_blocked) {
  if (!m.inside(i, j) || m.lethal(i, j)) return false;
  if (!m.blocked(i, j)) return true;
  return from_blocked && m.distance(i, j) >= from_dist;
}

bool line_clear(const Costmap& m, Point2 a, Point2 b) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * m.resolution()))));
  int ia, ja, ib, jb;
  if (!m.to_index(a.x, a.y, ia, ja) || !m.to_index(b.x, b.y, ib, jb)) return false;
  const double floor_dist = std::min(m.distance(ia, ja), m.distance(ib, jb));
  for (int s = 0; s <= n; ++s) {
    const double f = static_cast<double>(s) / n;
    int i, j;
    if (!m.to_index(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), i, j) || m.lethal(i, j))
      return false;
    if (m.blocked(i, j) && m.distance(i, j) < floor_dist) return false;
  }
  return true;
}

std::string where(Point2 p) {
  std::ostringstream os;
  os.precision(3);
  os << "(" << p.x << ", " << p.y << ")";
  return os.str();
}

}  // namespace

PlanResult AStarPlanner::plan(const Costmap& m, Point2 start, Point2 goal, const AStarConfig& cfg) {
  PlanResult r;
  const std::string bounds =
      m.empty() ? "empty map"
                : "map x " + where({m.origin_x(), m.origin_x() + m.width() * m.resolution()}) +
                      " y " + where({m.origin_y(), m.origin_y() + m.height() * m.resolution()});
  int si, sj, gi, gj;
  // 1. Validate start and goal.
  if (!m.to_index(start.x, start.y, si, sj)) {
    r.status = PlanStatus::StartOutside;
    r.text = "robot " + where(start) + " is outside the " + bounds;
    return r;
  }
  if (!m.to_index(goal.x, goal.y, gi, gj)) {
    r.status = PlanStatus::GoalOutside;
    r.text = "goal " + where(goal) + " is outside the " + bounds;
    return r;
  }
  if (m.lethal(si, sj)) {
    r.status = PlanStatus::StartBlocked;
    r.text = "robot " + where(start) + " stands in an obstacle cell";
    return r;
  }
  if (m.blocked(gi, gj)) {
    r.status = PlanStatus::GoalBlocked;
    r.text = "goal " + where(goal) + " is in an obstacle or closer than the robot radius to one";
    return r;
  }
  // 2. A* over 8-connected cells.
  const int w = m.width(), h = m.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> g(n, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  const double res = m.resolution();
  auto heur = [&](int i, int j) {
    const double dx = std::abs(i - gi), dy = std::abs(j - gj);
    return res * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  std::priority_queue<Node, std::vector<Node>, std::greater<Node>> open;
  const std::int32_t s_idx = sj * w + si, g_idx = gj * w + gi;
  g[s_idx] = 0.0f;
  open.push({static_cast<float>(heur(si, sj)), s_idx});
  static constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty() && r.expanded < cfg.max_expansions) {
    const Node cur = open.top();
    open.pop();
    if (closed[cur.idx]) continue;
    closed[cur.idx] = 1;
    ++r.expanded;
    if (cur.idx == g_idx) {
      found = true;
      break;
    }
    const int ci = cur.idx % w, cj = cur.idx / w;
    const bool cur_blocked = m.blocked(ci, cj);
    const double cur_dist = m.distance(ci, cj);
    for (int k = 0; k < 8; ++k) {
      const int ni = ci + kDi[k], nj = cj + kDj[k];
      if (!enterable(m, ni, nj, cur_dist, cur_blocked)) continue;
      if (k >= 4 && (m.lethal(ci + kDi[k], cj) || m.lethal(ci, cj + kDj[k])))
        continue;  // no corner cutting
      const std::int32_t ni_idx = nj * w + ni;
      if (closed[ni_idx]) continue;
      const double step = (k < 4 ? 1.0 : std::sqrt(2.0)) * res;
      const double ng = g[cur.idx] + step * (1.0 + 0.5 * (m.cost(ci, cj) + m.cost(ni, nj)));
      if (ng < g[ni_idx]) {
        g[ni_idx] = static_cast<float>(ng);
        parent[ni_idx] = cur.idx;
        open.push({static_cast<float>(ng + heur(ni, nj)), ni_idx});
      }
    }
  }
  if (!found) {
    r.status = PlanStatus::Unreachable;
    r.text = "no path from " + where(start) + " to " + where(goal) + " (" +
             std::to_string(r.expanded) + " cells searched" +
             (r.expanded >= cfg.max_expansions ? ", search limit hit)" : ")");
    return r;
  }
  // 3. Cells -> points, exact endpoints.
  std::vector<Point2> cells;
  for (std::int32_t c = g_idx; c != -1; c = parent[c]) cells.push_back(m.center(c % w, c / w));
  std::reverse(cells.begin(), cells.end());
  cells.front() = start;
  cells.back() = goal;
  // 4. Line-of-sight shortcutting (greedy: extend while the straight segment stays clear).
  std::vector<Point2> knots{cells.front()};
  if (cfg.shortcut) {
    std::size_t anchor = 0;
    while (anchor + 1 < cells.size()) {
      std::size_t k = anchor + 1;
      while (k + 1 < cells.size() && line_clear(m, cells[anchor], cells[k + 1])) ++k;
      knots.push_back(cells[k]);
      anchor = k;
    }
  } else {
    knots = cells;
  }
  // 5. Resample at `spacing`.
  r.path.push_back(knots.front());
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const Point2 a = knots[k - 1], b = knots[k];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    r.length += len;
    const int steps = std::max(1, static_cast<int>(std::ceil(len / std::max(1e-3, cfg.spacing))));
    for (int s = 1; s <= steps; ++s) {
      const double f = static_cast<double>(s) / steps;
      r.path.push_back({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)});
    }
  }
  r.status = PlanStatus::Ok;
  r.text = "path of " + std::to_string(r.length).substr(0, 5) + " m, " +
           std::to_string(r.expanded) + " cells searched";
  return r;
}

bool AStarPlanner::blocked(const Costmap& m, const std::vector<Point2>& path, std::size_t from) {
  // The first robot radius of the path may lie in the band (the robot stands there).
  const std::size_t grace =
      from + 2 * static_cast<std::size_t>(std::ceil(m.robot_radius() / (0.5 * m.resolution())));
  for (std::size_t k = from; k < path.size(); ++k) {
    int i, j;
    if (!m.to_index(path[k].x, path[k].y, i, j)) continue;
    if (m.lethal(i, j) || (k > grace && m.blocked(i, j))) return true;
  }
  return false;
}

}  // namespace peral::planner
