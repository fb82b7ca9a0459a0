#include "peral/experiment/plots.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "peral/metrics/atomic_file.hpp"
#include "peral/plot/line_plot.hpp"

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
    auto want = [&](const char* p) { return std::find(spec_.plots.begin(), spec_.plots.end(), p) != spec_.plots.end(); };
    for (std::size_t w = 0; w < spec_.worlds.size(); ++w) {
      for (std::size_t t = 0; t < spec_.trajectories.size(); ++t) {
        if (want("trajectory")) trajectory(w, t);
        if (want("tracking_error")) tracking_error(w, t);
      }
      if (want("completeness")) completeness(w);
      if (want("pitch")) pitch(w);
    }
    return written_;
  }

 private:
  // The first successful run of (world, platform, trajectory), lowest seed first.
  const RunResult* first(std::size_t w, std::size_t p, std::size_t t) const {
    for (const auto& r : results_)
      if (r.job.world == w && r.job.platform == p && r.job.trajectory == t && r.m.status == "ok") return &r;
    return nullptr;
  }
  std::string path(const RunResult& r, const char* file) const { return (fs::path(out_) / r.run_dir / file).string(); }

  void save(const plot::LinePlot& lp, const std::string& name) {
    if (lp.size() == 0) {
      if (notes_) notes_->push_back("no data for " + name);
      return;
    }
    std::string why;
    const std::string rel = "plots/" + name;
    if (lp.save_png((fs::path(out_) / rel).string(), 900, 600, &why)) written_.push_back(rel);
    else if (notes_) notes_->push_back(why);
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
    plot::LinePlot lp("Trajectory vs reference: " + spec_.worlds[w].label + ", " + spec_.trajectories[t].label,
                      "x [m]", "y [m]");
    lp.equal_aspect(true);
    bool have_ref = false;
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      const auto* r = first(w, p, t);
      Table ts, ref;
      if (!r || !load_table(path(*r, "timeseries.csv"), ts)) continue;
      if (!have_ref && load_table(path(*r, "reference.csv"), ref) && !ref["x_m"].empty()) {
        plot::Series s{"reference", ref["x_m"], ref["y_m"], plot::kBlack, plot::Series::Style::Dashed, 2};
        lp.add(s);
        have_ref = true;
      }
      lp.add(series(p, ts["truth_x_m"], ts["truth_y_m"]));
    }
    save(lp, "trajectory_" + slug(spec_.worlds[w].name) + "_" + slug(spec_.trajectories[t].name) + ".png");
  }

  void tracking_error(std::size_t w, std::size_t t) {
    plot::LinePlot lp("Tracking error: " + spec_.worlds[w].label + ", " + spec_.trajectories[t].label,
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
    save(lp, "tracking_error_" + slug(spec_.worlds[w].name) + "_" + slug(spec_.trajectories[t].name) + ".png");
  }

  // Mean over the platform's successful runs in this world, step-held on a 1 s grid.
  void completeness(std::size_t w) {
    plot::LinePlot lp("Map completeness over time: " + spec_.worlds[w].label, "time [s]", "completeness [%]");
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
    plot::LinePlot lp("LiDAR (drive unit) pitch: " + spec_.worlds[w].label + ", " + spec_.trajectories[0].label,
                      "time [s]", "pitch [deg]");
    for (std::size_t p = 0; p < spec_.platforms.size(); ++p) {
      const auto* r = first(w, p, 0);
      Table ts;
      if (!r || !load_table(path(*r, "timeseries.csv"), ts)) continue;
      lp.add(series(p, ts["t_s"], ts["lidar_pitch_deg"]));
    }
    save(lp, "pitch_" + slug(spec_.worlds[w].name) + ".png");
  }

  const ExperimentSpec& spec_;
  const std::vector<RunResult>& results_;
  std::string out_;
  std::vector<std::string>* notes_;
  std::vector<std::string> written_;
};

}  // namespace

std::vector<std::string> make_plots(const ExperimentSpec& spec, const std::vector<RunResult>& results,
                                    const std::string& out_dir, std::vector<std::string>* notes) {
  try {
    return PlotMaker(spec, results, out_dir, notes).make();
  } catch (const std::exception& e) {
    if (notes) notes->push_back(std::string("plotting stopped: ") + e.what());
    return {};
  }
}

}  // namespace peral::experiment
