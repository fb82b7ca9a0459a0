#pragma once
// An experiment: a matrix of worlds x platforms x trajectories x seeds over one stack
// template. Parsed from YAML; every error names file, line and key.
#include <yaml-cpp/yaml.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace peral::experiment {

class ExperimentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One axis entry: a name plus per-component param overrides ({component: {param: value}};
/// the key `host` overrides host settings).
struct Variant {
  std::string name;
  std::string label;     ///< for tables and legends (defaults to name)
  YAML::Node overrides;  ///< map, possibly empty
  int line{0};           ///< 1-based line in the experiment file
};

/// The region of interest a run is scored over (declared before running, with a reason).
struct RegionSpec {
  std::string kind{
      "all"};          ///< all | path (discs around the planned path) | polygon | room (the floor)
  double radius{1.5};  ///< [m] path: disc radius D
  std::vector<std::vector<double>> polygon;  ///< polygon: [x, y] vertices [m]
  std::string describe() const;  ///< "discs of 1.5 m around the planned path", for summary.md
};

struct WorldSpec : Variant {
  std::string file;  ///< world YAML, absolute
  std::vector<double>
      target;  ///< [m] true ground targets, x,y,z per target (x,y for one); empty = none
  std::vector<double>
      floor;       ///< [m] the world file's floor rectangle [x0, x1, y0, y1] (empty if none)
  RegionSpec roi;  ///< the experiment's roi unless the world overrides it
  std::vector<double> start;  ///< [x m, y m, yaw deg]; default: the world file's `start`
  std::map<std::string, std::vector<double>>
      starts;  ///< per-trajectory start (shapes that need room)
};

struct ReferenceSpec {
  bool enabled{true};            ///< build reference maps (else completeness is -1)
  double resolution{0.1};        ///< [m] evaluation voxel size
  std::string extension{"pcd"};  ///< reference file type (pcd | bt)
  std::vector<std::string> args{"--resolution",
                                "${resolution}"};  ///< extra args for `peral world reference`
  double tolerance{-1.0};  ///< [m] robust completeness match distance; < 0 = resolution
};

struct MetricsSpec {
  double detection_radius{0.75};  ///< [m]
  double divergence_ate_m{2.0};   ///< [m]
  double sample_rate{20.0};       ///< [Hz]
  std::string ate_align{"none"};
  bool require_odometry{true};  ///< a run without any odom message failed
};

struct ExperimentSpec {
  std::string file;  ///< absolute path of the experiment YAML
  std::string name;
  std::string description;
  std::string stack_file;   ///< host config template, absolute
  YAML::Node stack;         ///< parsed template
  double duration_s{60.0};  ///< [s] simulated time per run
  double timeout_s{0.0};    ///< [s] wall limit per run; 0 = 60 + 10 x duration
  std::vector<std::uint64_t> seeds{1};
  ReferenceSpec reference;
  MetricsSpec metrics;
  std::vector<WorldSpec> worlds;
  std::vector<Variant> platforms;
  std::vector<Variant> trajectories;
  std::string energy_baseline;  ///< platform whose mean energy is 100 % (excitation overhead)
  RegionSpec roi;               ///< region of interest (default: the whole reference)
  std::vector<double>
      roi_sweep;  ///< [m] radii D of the completeness-vs-D plot (default 0.5 .. room size)
  std::vector<std::string> plots{"trajectory", "tracking_error", "completeness", "pitch",
                                 "map",        "roi_sweep",      "tradeoff"};
  /// Trade-off plot: the platforms of one curve (fixed amplitudes) and single points (adaptive).
  std::vector<std::string> tradeoff_curve;
};

/// Parse and validate `path` (also loads the stack template and checks that every override
/// names a component of it). Throws ExperimentError("file:line: ...").
ExperimentSpec load_experiment(const std::string& path);
/// Same from text; `path` is used for messages and to resolve relative files.
ExperimentSpec parse_experiment(const std::string& text, const std::string& path);

}  // namespace peral::experiment
