#include "peral/experiment/plots.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <Eigen/Core>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "peral/metrics/atomic_file.hpp"
#include "peral/plot/figure.hpp"
#include "peral/plot/line_plot.hpp"
#include "peral/util/pcd.hpp"

namespace fs = std::filesystem;

namespace peral::experiment {
namespace {

// A CSV file as named numeric columns (empty cells are NaN).
struct Table {
  std::map<std::string, std::vector<double>> cols;
  const std::vector<double>& operator[](const std::string& k) const {
    static const std::vector<double> none;
    auto it = cols.find(k);
    return it == cols.end() ? none : it->second;
  }
};

bool load_table(const std::string& path, Table& t) {
  std::string text;
  if (!metrics::read_file(path, text)) return false;
  const auto rows = parse_csv(text);
  if (rows.size() < 2) return false;
  for (std::size_t r = 1; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[0].size(); ++c) {
      const std::string cell = c < rows[r].size() ? rows[r][c] : "";
      char* end = nullptr;
      const double v = cell.empty() ? std::nan("") : std::strtod(cell.c_str(), &end);
      t.cols[rows[0][c]].push_back(v);
    }
  return true;
}

// x, y, z of a PCD file (peral::util's reader: any encoding, finite points only); max_points
// keeps every n-th point so huge maps stay cheap to draw.
bool load_pcd_xyz(const std::string& path, std::vector<Eigen::Vector3f>& out,
                  std::size_t max_points = 200000) {
  auto r = util::read_pcd(path, {max_points});
  if (!r.ok || r.points.empty()) return false;
  out.insert(out.end(), r.points.begin(), r.points.end());
  return true;
}

std::string slug(std::string s) {
  for (auto& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return s;
}

class PlotMaker {
 public:
  PlotMaker(const ExperimentSpec& s, const std::vector<RunResult>& r, const std::string& out,
            std::vector<std::string>* notes)
      : spec_(s), results_(r), out_(out), notes_(notes) {
    fs::create_directories(fs::path(out_) / "plots");
  }

  std::vector<std::string> make() {
    auto want = [&](const char* p) {
      return std::find(spec_.plots.begin(), spec_.plots.end(), p) != spec_.plots.end();
    };
    auto ran = [&](std::size_t w, long t) {
      return std::any_of(results_.begin(), results_.end(), [&](const RunResult& r) {
        return r.job.world == w && (t < 0 || r.job.trajectory == std::size_t(t));
      });
    };
    for (std::size_t w = 0; w < spec_.worlds.size(); ++w) {
      if (!ran(w, -1)) continue;
      for (std::size_t t = 0; t < spec_.trajectories.size(); ++t) {
        if (!ran(w, static_cast<long>(t))) continue;
        if (want("trajectory")) trajectory(w, t);
        if (want("tracking_error")) tracking_error(w, t);
      }
      if (want("completeness")) completeness(w);
      if (want("pitch")) pitch(w);
      if (want("map")) map_topdown(w);
      if (want("roi_sweep")) roi_sweep(w);
    }
    if (want("tradeoff") && !spec_.tradeoff_curve.empty()) {
      tradeoff(-1);
      for (std::size_t t = 0; t < spec_.trajectories.size(); ++t) tradeoff(static_cast<long>(t));
    }
    return written_;
  }

 private:
  // The first successful run of (world, platform, trajectory), lowest seed first.
  const RunResult* first(std::size_t w, std::size_t p, std::size_t t) const {
    for (const auto& r : results_)
      if (r.job.world == w && r.job.platform == p && r.job.trajectory == t && r.m.status == "ok")
        return &r;
    return nullptr;
  }
  std::string path(const RunResult& r, const char* file) const {
    return (fs::path(out_) / r.run_dir / file).string();
  }

  void save(const plot::LinePlot& lp, const std::string& name) {
    if (lp.size() == 0) {
      if (notes_) notes_->push_back("no data for " + name);
      return;
    }
    // PNG for summary.md, SVG (vector, same layout) for papers.
    const std::string rel = "plots/" + name;
    std::string why;
    if (lp.save((fs::path(out_) / rel).string(), 900, 600, &why))
      written_.push_back(rel);
    else if (notes_)
      notes_->push_back(why);
    const std::string svg = (fs::path(out_) / rel).replace_extension(".svg").string();
    if (!lp.save(svg, 900, 600, &why) && notes_) notes_->push_back(why);
  }

  plot::Series series(std::size_t p, std::vector<double> x, std::vector<double> y) const {
    plot::Series s;
    s.label = spec_.platforms[p].label;
    s.x = std::move(x);
    s.y = std::move(y);
    s.color = plot::palette(p);
    return s;
  }

  void trajectory(std::size_t w, std::size_t t) {
    plot::LinePlot lp(
        "Trajectory vs reference: " + spec_.worlds[w].label + ", " + spec_.trajectories[t].label,
        "x [m]", "y [m]");
    lp.equal_aspect(true);
    bool have_ref = false;
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      const auto* r = first(w, p, t);
      Table ts, ref;
      if (!r || !load_table(path(*r, "timeseries.csv"), ts)) continue;
      if (!have_ref && load_table(path(*r, "reference.csv"), ref) && !ref["x_m"].empty()) {
        plot::Series s{"reference",
                       ref["x_m"],
                       ref["y_m"],
                       plot::Color{30, 30, 30},
                       plot::Series::Style::Dashed,
                       2};
        lp.add(s);
        have_ref = true;
      }
      lp.add(series(p, ts["truth_x_m"], ts["truth_y_m"]));
    }
    if (spec_.worlds[w].target.size() >= 2 && lp.size() > 0)
      lp.add({"true target",
              {spec_.worlds[w].target[0]},
              {spec_.worlds[w].target[1]},
              plot::Color{200, 0, 0},
              plot::Series::Style::Points,
              9});
    save(lp, "trajectory_" + slug(spec_.worlds[w].name) + "_" + slug(spec_.trajectories[t].name) +
                 ".png");
  }

  void tracking_error(std::size_t w, std::size_t t) {
    plot::LinePlot lp(
        "Tracking error: " + spec_.worlds[w].label + ", " + spec_.trajectories[t].label,
        "progress along the reference [%]", "tracking error [m]");
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      const auto* r = first(w, p, t);
      Table ts;
      if (!r || !load_table(path(*r, "timeseries.csv"), ts)) continue;
      std::vector<double> x = ts["progress"], y = ts["tracking_error_m"];
      for (auto& v : x) v *= 100.0;
      lp.add(series(p, x, y));
    }
    lp.x_range(0, 100);
    save(lp, "tracking_error_" + slug(spec_.worlds[w].name) + "_" +
                 slug(spec_.trajectories[t].name) + ".png");
  }

  // Mean over the platform's successful runs in this world, step-held on a 1 s grid.
  void completeness(std::size_t w) {
    plot::LinePlot lp("Map completeness over time: " + spec_.worlds[w].label, "time [s]",
                      "completeness [%]");
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      std::vector<double> sum, cnt;
      for (const auto& r : results_) {
        Table c;
        if (r.job.world != w || r.job.platform != p || r.m.status != "ok") continue;
        if (!load_table(path(r, "completeness.csv"), c)) continue;
        const auto& ts = c["t_s"];
        const auto& v = c["completeness"];
        std::size_t k = 0;
        double held = std::nan("");
        for (std::size_t g = 0; g <= static_cast<std::size_t>(spec_.duration_s); ++g) {
          while (k < ts.size() && ts[k] <= static_cast<double>(g) + 1e-9) held = v[k++];
          if (sum.size() <= g) sum.resize(g + 1, 0.0), cnt.resize(g + 1, 0.0);
          if (std::isfinite(held) && held >= 0) sum[g] += held * 100.0, cnt[g] += 1;
        }
      }
      std::vector<double> x, y;
      for (std::size_t g = 0; g < sum.size(); ++g) {
        x.push_back(static_cast<double>(g));
        y.push_back(cnt[g] > 0 ? sum[g] / cnt[g] : std::nan(""));
      }
      if (!x.empty()) lp.add(series(p, x, y));
    }
    lp.y_range(0, 100);
    save(lp, "completeness_" + slug(spec_.worlds[w].name) + ".png");
  }

  void pitch(std::size_t w) {
    plot::LinePlot lp(
        "LiDAR (drive unit) pitch: " + spec_.worlds[w].label + ", " + spec_.trajectories[0].label,
        "time [s]", "pitch [deg]");
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      const auto* r = first(w, p, 0);
      Table ts;
      if (!r || !load_table(path(*r, "timeseries.csv"), ts)) continue;
      lp.add(series(p, ts["t_s"], ts["lidar_pitch_deg"]));
    }
    save(lp, "pitch_" + slug(spec_.worlds[w].name) + ".png");
  }

  // Fig. 5: top-down view of low occupied voxels (0.05-0.5 m, where a fixed horizontal LiDAR is
  // blind), reference first, then each platform's map from its first successful run.
  void map_topdown(std::size_t w) {
    const double zlo = 0.05, zhi = 0.5;
    auto panel = [&](const std::string& title, const std::vector<Eigen::Vector3f>& pts,
                     plot::Color c, int size = 2) {
      plot::LinePlot lp(title, "x [m]", "y [m]");
      lp.equal_aspect(true);
      plot::Series s;
      s.style = plot::Series::Style::Points;
      s.width = size;
      s.color = c;
      for (const auto& p : pts)
        if (p.z() > zlo && p.z() <= zhi) s.x.push_back(p.x()), s.y.push_back(p.y());
      if (!s.x.empty()) lp.add(s);
      if (xr_) lp.x_range(xr_->first, xr_->second), lp.y_range(yr_->first, yr_->second);
      return lp;
    };
    std::vector<plot::LinePlot> panels;
    std::vector<Eigen::Vector3f> ref;
    const RunResult* any = nullptr;
    for (const auto& r : results_)
      if (r.job.world == w && r.m.status == "ok") any = any ? any : &r;
    if (!any) return;
    // The reference file path is in the run's host config (mapping.reference); the mapping may
    // load the survey's .bt, the PCD with the survey points lies beside it.
    xr_.reset();
    try {
      const YAML::Node host = YAML::LoadFile(path(*any, "host.yaml"));
      for (const auto& c : host["components"])
        if (c["params"] && c["params"]["reference"])
          load_pcd_xyz(fs::path(c["params"]["reference"].as<std::string>())
                           .replace_extension(".pcd")
                           .string(),
                       ref);
    } catch (const YAML::Exception&) {}
    if (!ref.empty()) {
      float x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
      for (const auto& p : ref)
        x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()),
        y1 = std::max(y1, p.y());
      xr_ = {x0, x1};
      yr_ = {y0, y1};
      panels.push_back(panel("Reference", ref, plot::Color{90, 90, 90}, 4));  // coarser voxels
    }
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      const auto* r = first(w, p, 0);
      std::vector<Eigen::Vector3f> pts;
      if (r && load_pcd_xyz(path(*r, "map.pcd"), pts))
        panels.push_back(panel(spec_.platforms[p].label, pts, plot::palette(p)));
    }
    if (panels.size() < 2) {
      if (notes_)
        notes_->push_back("map plot for " + spec_.worlds[w].name +
                          ": no reference or no map.pcd files");
      return;
    }
    const int cols = std::min<int>(4, static_cast<int>(panels.size()));
    const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
    const double pw = 480, ph = 380, top = plot::Figure::title_height();
    plot::Figure all(cols * pw, rows * ph + top);
    all.title("Top-down map, occupied 0.05-0.5 m: " + spec_.worlds[w].label);
    for (std::size_t i = 0; i < panels.size(); ++i)
      all.add(panels[i], {static_cast<double>(i % cols) * pw,
                          top + static_cast<double>(i / cols) * ph, pw, ph});
    // PNG only: up to 200k points per panel make an SVG of many megabytes.
    const std::string rel = "plots/map_" + slug(spec_.worlds[w].name) + ".png";
    std::string why;
    if (all.save((fs::path(out_) / rel).string(), &why))
      written_.push_back(rel);
    else if (notes_)
      notes_->push_back(why);
  }

  // Completeness against the disc radius D around the planned path (mean over the platform's
  // successful runs in this world): where the platforms separate, instead of one radius.
  void roi_sweep(std::size_t w) {
    plot::LinePlot lp("Completeness within D of the planned path: " + spec_.worlds[w].label +
                          " (dashed: near-ground)",
                      "D [m]", "completeness [%]");
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      std::map<double, std::pair<double, double>> all, near;  // D -> (sum, n)
      for (const auto& r : results_) {
        Table c;
        if (r.job.world != w || r.job.platform != p || r.m.status != "ok") continue;
        if (!load_table(path(r, "roi_sweep.csv"), c)) continue;
        for (std::size_t i = 0; i < c["radius_m"].size(); ++i) {
          const double d = c["radius_m"][i], v = c["completeness"][i],
                       vn = c["completeness_near_ground"][i];
          if (v >= 0) all[d].first += 100 * v, all[d].second += 1;
          if (vn >= 0) near[d].first += 100 * vn, near[d].second += 1;
        }
      }
      auto line = [&](const std::map<double, std::pair<double, double>>& m, bool dashed) {
        std::vector<double> x, y;
        for (const auto& [d, sn] : m) x.push_back(d), y.push_back(sn.first / sn.second);
        if (x.empty()) return;
        auto s = series(p, x, y);
        if (dashed) s.style = plot::Series::Style::Dashed, s.label.clear();
        lp.add(s);
      };
      line(all, false);
      line(near, true);
    }
    lp.y_range(0, 100);
    save(lp, "roi_sweep_" + slug(spec_.worlds[w].name) + ".png");
  }

  // The trade-off PERAL is about: near-ground completeness in the region of interest against
  // mean tracking error, one point per platform (setting); bars = std over seeds of the per-seed
  // mean (t < 0: all trajectories pooled per seed). The tradeoff_curve platforms are joined.
  void tradeoff(long t) {
    struct Pt {
      double x, y, sx, sy;
    };
    auto point = [&](std::size_t p, Pt& out) {
      std::map<std::uint64_t, std::array<double, 3>> by_seed;  // seed -> (sum x, sum y, n)
      for (const auto& r : results_) {
        if (r.job.platform != p || r.m.status != "ok" ||
            (t >= 0 && r.job.trajectory != std::size_t(t)))
          continue;
        if (r.m.tracking_error_mean_m < 0 || r.m.completeness_roi_near_ground < 0) continue;
        auto& a = by_seed[r.job.seed];
        a[0] += r.m.tracking_error_mean_m, a[1] += 100 * r.m.completeness_roi_near_ground,
            a[2] += 1;
      }
      if (by_seed.empty()) return false;
      double sx = 0, sy = 0, qx = 0, qy = 0, n = 0;
      for (const auto& [seed, a] : by_seed) {
        const double x = a[0] / a[2], y = a[1] / a[2];
        sx += x, sy += y, qx += x * x, qy += y * y, n += 1;
      }
      out = {sx / n, sy / n, n > 1 ? std::sqrt(std::max(0.0, (qx - sx * sx / n) / (n - 1))) : 0.0,
             n > 1 ? std::sqrt(std::max(0.0, (qy - sy * sy / n) / (n - 1))) : 0.0};
      return true;
    };
    const std::string what = t < 0 ? std::string("all shapes") : spec_.trajectories[t].label;
    plot::LinePlot lp("Near-ground completeness (ROI) vs tracking error: " + what,
                      "mean tracking error [m]", "near-ground completeness in the ROI [%]");
    plot::Series curve{"fixed amplitude",         {}, {}, plot::Color{60, 60, 60},
                       plot::Series::Style::Line, 2};
    for (const auto& name : spec_.tradeoff_curve)
      for (std::size_t p = 0; p < spec_.platforms.size(); ++p)
        if (Pt q; spec_.platforms[p].name == name && point(p, q))
          curve.x.push_back(q.x), curve.y.push_back(q.y);
    if (curve.x.size() > 1) lp.add(curve);
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      Pt q;
      if (!point(p, q)) continue;
      lp.add({"",
              {q.x - q.sx, q.x + q.sx},
              {q.y, q.y},
              plot::palette(p),
              plot::Series::Style::Line,
              1});
      lp.add({"",
              {q.x, q.x},
              {q.y - q.sy, q.y + q.sy},
              plot::palette(p),
              plot::Series::Style::Line,
              1});
      lp.add({spec_.platforms[p].label,
              {q.x},
              {q.y},
              plot::palette(p),
              plot::Series::Style::Points,
              9});
    }
    save(lp,
         "tradeoff" + (t < 0 ? std::string() : "_" + slug(spec_.trajectories[t].name)) + ".png");
  }

  std::optional<std::pair<double, double>> xr_, yr_;
  const ExperimentSpec& spec_;
  const std::vector<RunResult>& results_;
  std::string out_;
  std::vector<std::string>* notes_;
  std::vector<std::string> written_;
};

}  // namespace

std::vector<std::string> make_plots(const ExperimentSpec& spec,
                                    const std::vector<RunResult>& results,
                                    const std::string& out_dir, std::vector<std::string>* notes) {
  try {
    return PlotMaker(spec, results, out_dir, notes).make();
  } catch (const std::exception& e) {
    if (notes) notes->push_back(std::string("plotting stopped: ") + e.what());
    return {};
  }
}

}  // namespace peral::experiment
