#include "peral/sim/world.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace peral::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;
// Every number of a world file (metres, degrees, counts) is within ±kMaxValue: 1e300 passed the
// finiteness check and became an inf vertex (float(1e300)), 1e12 segments overflowed int, 5e7
// segments allocated gigabytes (found by fuzz_world).
constexpr double kMaxValue = 1e5;
constexpr int kMaxSegments = 1024;

/// Parses one world document; every error carries source:line and the key.
class Parser {
 public:
  Parser(std::string source, std::string base_dir)
      : src_(std::move(source)), base_(std::move(base_dir)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key,
                         const std::string& why) const {
    std::ostringstream os;
    os << src_;
    if (n.IsDefined() && n.Mark().line >= 0) os << ":" << n.Mark().line + 1;
    os << ": key '" << key << "': " << why;
    throw WorldError(os.str());
  }

  void only_keys(const YAML::Node& n, const std::string& what,
                 const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, what, "expected a map");
    for (const auto& kv : n) {
      const auto k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, what + "." + k, "unknown key (valid: " + list + ")");
      }
    }
  }

  double num(const YAML::Node& parent, const std::string& key, std::optional<double> def,
             bool positive = false, bool nonneg = false) const {
    const YAML::Node n = parent[key];
    if (!n) {
      if (!def) fail(parent, key, "missing required key");
      return *def;
    }
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number, got '" + n.as<std::string>("?") + "'");
    }
    if (!std::isfinite(v)) fail(n, key, "must be finite");
    if (std::abs(v) > kMaxValue) fail(n, key, "must be within ±1e5, got " + std::to_string(v));
    if (positive && v <= 0) fail(n, key, "must be > 0, got " + std::to_string(v));
    if (nonneg && v < 0) fail(n, key, "must be >= 0, got " + std::to_string(v));
    return v;
  }

  std::vector<double> vec(const YAML::Node& parent, const std::string& key, std::size_t n_min,
                          std::size_t n_max,
                          std::optional<std::vector<double>> def = std::nullopt) const {
    const YAML::Node n = parent[key];
    if (!n) {
      if (!def) fail(parent, key, "missing required key");
      return *def;
    }
    if (!n.IsSequence() || n.size() < n_min || n.size() > n_max)
      fail(n, key,
           "expected a list of " + std::to_string(n_min) +
               (n_min == n_max ? "" : ".." + std::to_string(n_max)) + " numbers");
    std::vector<double> out;
    for (const auto& e : n) {
      try {
        out.push_back(e.as<double>());
      } catch (const YAML::Exception&) {
        fail(e, key, "expected a number");
      }
      if (!(std::abs(out.back()) <= kMaxValue))
        fail(e, key, "expected a finite number within ±1e5");
    }
    return out;
  }

  /// Start a primitive: material (default `mat`), reflectivity override, category (default `cat`;
  /// nullopt = by height: low_object when its top is <= kLowObjectHeight, else furniture).
  /// Returns the surface its triangles carry; finish() closes it.
  Surface begin(World& w, const YAML::Node& n, const std::string& type, SurfaceKind kind,
                Material mat, std::optional<Category> cat) {
    if (const YAML::Node m = n["material"]) {
      const auto parsed = parse_material(m.as<std::string>(""));
      if (!parsed)
        fail(m, "material",
             "unknown material '" + m.as<std::string>("?") + "' (valid: " + material_names() + ")");
      mat = *parsed;
    }
    const double r = num(n, "reflectivity", double(default_reflectivity(mat)));
    if (r < 0 || r > 1) fail(n["reflectivity"], "reflectivity", "must be in [0, 1]");
    auto_category_ = !cat.has_value();
    if (const YAML::Node c = n["category"]) {
      const auto parsed = parse_category(c.as<std::string>(""));
      if (!parsed)
        fail(c, "category",
             "unknown category '" + c.as<std::string>("?") + "' (valid: " + category_names() + ")");
      cat = *parsed;
      auto_category_ = false;
    }
    WorldPrimitive p;
    p.id = static_cast<std::uint32_t>(w.primitives.size());
    p.type = type;
    p.name = n["name"] ? n["name"].as<std::string>() : type + "_" + std::to_string(p.id);
    p.material = mat;
    p.reflectivity = static_cast<float>(r);
    p.category = cat.value_or(Category::Furniture);
    p.first_triangle = w.mesh.size();
    w.primitives.push_back(p);
    return {kind, p.reflectivity, p.category, p.id};
  }

  /// Close the primitive begun last: bounds, triangle range, height-derived category.
  void finish(World& w) {
    WorldPrimitive& p = w.primitives.back();
    p.triangle_count = w.mesh.size() - p.first_triangle;
    for (std::size_t t = p.first_triangle; t < w.mesh.size(); ++t)
      for (int k = 0; k < 3; ++k)
        p.bounds.extend(w.mesh.vertices[w.mesh.triangles[t][k]].cast<double>());
    if (auto_category_) {
      p.category =
          p.bounds.max().z() <= kLowObjectHeight + 1e-6 ? Category::LowObject : Category::Furniture;
      for (std::size_t t = p.first_triangle; t < w.mesh.size(); ++t)
        w.mesh.surfaces[t].category = p.category;
    }
  }

  static Eigen::Isometry3f pose(double x, double y, double z, double yaw) {
    Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
    T.translation() = Eigen::Vector3f(float(x), float(y), float(z));
    T.linear() = Eigen::AngleAxisf(float(yaw), Eigen::Vector3f::UnitZ()).toRotationMatrix();
    return T;
  }

  Eigen::Vector3f size3(const YAML::Node& n, const std::string& key) const {
    const auto s = vec(n, key, 3, 3);
    for (double v : s)
      if (v <= 0) fail(n[key], key, "sizes must be > 0 (negative or zero size)");
    return Eigen::Vector3f(float(s[0]), float(s[1]), float(s[2]));
  }

  void box(const YAML::Node& n, World& w) {
    only_keys(n, "box",
              {"center", "size", "yaw_deg", "material", "reflectivity", "category", "name"});
    const Surface sf = begin(w, n, "box", SurfaceKind::Object, Material::Wood, std::nullopt);
    const auto c = vec(n, "center", 3, 3);
    w.mesh.add_box(pose(c[0], c[1], c[2], num(n, "yaw_deg", 0.0) * kDeg), size3(n, "size"), sf);
    finish(w);
  }

  void cylinder(const YAML::Node& n, World& w) {
    only_keys(
        n, "cylinder",
        {"center", "radius", "height", "segments", "material", "reflectivity", "category", "name"});
    const Surface sf = begin(w, n, "cylinder", SurfaceKind::Object, Material::Metal, std::nullopt);
    const auto c = vec(n, "center", 2, 3);
    const int seg = static_cast<int>(num(n, "segments", 16.0, true));  // |v| <= 1e5: fits
    if (seg < 3 || seg > kMaxSegments)
      fail(n["segments"], "segments", "need 3.." + std::to_string(kMaxSegments));
    w.mesh.add_cylinder(pose(c[0], c[1], c.size() > 2 ? c[2] : 0.0, 0),
                        float(num(n, "radius", {}, true)), float(num(n, "height", {}, true)), seg,
                        sf);
    finish(w);
  }

  void wall(const YAML::Node& n, World& w) {
    only_keys(
        n, "wall",
        {"from", "to", "height", "thickness", "material", "reflectivity", "category", "name"});
    const auto a = vec(n, "from", 2, 2), b = vec(n, "to", 2, 2);
    const double h = num(n, "height", 2.5, true), t = num(n, "thickness", 0.1, true);
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (len <= 0) fail(n["to"], "to", "wall has zero length");
    const Surface sf = begin(w, n, "wall", SurfaceKind::Wall, Material::Wall, Category::Wall);
    w.mesh.add_box(pose(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * h,
                        std::atan2(b[1] - a[1], b[0] - a[0])),
                   Eigen::Vector3f(float(len + t), float(t), float(h)), sf);
    finish(w);
  }

  void ramp(const YAML::Node& n, World& w) {
    only_keys(n, "ramp",
              {"foot", "yaw_deg", "length", "width", "angle_deg", "platform", "material",
               "reflectivity", "category", "name"});
    const auto f = vec(n, "foot", 2, 2);
    const double yaw = num(n, "yaw_deg", 0.0) * kDeg, len = num(n, "length", {}, true),
                 width = num(n, "width", {}, true), ang = num(n, "angle_deg", {}, true) * kDeg;
    if (ang >= 80 * kDeg) fail(n["angle_deg"], "angle_deg", "must be < 80");
    const double plat = num(n, "platform", 0.0, false, true);
    // A ramp is drivable ground (its surface is "floor" for near-ground scoring).
    const Surface s = begin(w, n, "ramp", SurfaceKind::Ramp, Material::Wood, Category::Floor);
    const auto T = pose(f[0], f[1], 0, yaw);
    w.mesh.add_ramp(T, float(len), float(width), float(ang), s);
    const double h = len * std::tan(ang);
    if (plat > 0) {  // flat top so a robot can drive off the ramp onto something
      Eigen::Isometry3f P = T;
      P.translate(Eigen::Vector3f(float(len + 0.5 * plat), 0, float(0.5 * h)));
      w.mesh.add_box(P, Eigen::Vector3f(float(plat), float(width), float(h)), s);
    }
    finish(w);
    w.ramps.push_back({{f[0], f[1], yaw}, len, width, ang});
  }

  void table(const YAML::Node& n, World& w) {
    only_keys(n, "table",
              {"center", "size", "height", "yaw_deg", "leg_radius", "material", "reflectivity",
               "category", "name"});
    const auto c = vec(n, "center", 2, 2), s = vec(n, "size", 2, 2);
    if (s[0] <= 0 || s[1] <= 0)
      fail(n["size"], "size", "sizes must be > 0 (negative or zero size)");
    const double h = num(n, "height", 0.75, true), lr = num(n, "leg_radius", 0.025, true);
    const Surface sf =
        begin(w, n, "table", SurfaceKind::Object, Material::Wood, Category::Furniture);
    const auto T = pose(c[0], c[1], 0, num(n, "yaw_deg", 0.0) * kDeg);
    Eigen::Isometry3f top = T;
    top.translate(Eigen::Vector3f(0, 0, float(h - 0.015)));
    w.mesh.add_box(top, Eigen::Vector3f(float(s[0]), float(s[1]), 0.03f), sf);
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        Eigen::Isometry3f L = T;
        L.translate(Eigen::Vector3f(float(sx * (0.5 * s[0] - 2 * lr)),
                                    float(sy * (0.5 * s[1] - 2 * lr)), 0));
        w.mesh.add_cylinder(L, float(lr), float(h - 0.03), 8, sf);
      }
    finish(w);
  }

  void chair(const YAML::Node& n, World& w) {
    only_keys(n, "chair",
              {"center", "yaw_deg", "seat_height", "material", "reflectivity", "category", "name"});
    const auto c = vec(n, "center", 2, 2);
    const double sh = num(n, "seat_height", 0.45, true);
    const Surface sf =
        begin(w, n, "chair", SurfaceKind::Object, Material::Fabric, Category::Furniture);
    const auto T = pose(c[0], c[1], 0, num(n, "yaw_deg", 0.0) * kDeg);
    const float a = 0.42f, legr = 0.012f;
    Eigen::Isometry3f seat = T;
    seat.translate(Eigen::Vector3f(0, 0, float(sh - 0.02)));
    w.mesh.add_box(seat, Eigen::Vector3f(a, a, 0.04f), sf);
    Eigen::Isometry3f back = T;  // backrest on the -x side (chair faces +x)
    back.translate(Eigen::Vector3f(-0.5f * a + 0.015f, 0, float(sh + 0.22)));
    w.mesh.add_box(back, Eigen::Vector3f(0.03f, a, 0.36f), sf);
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        Eigen::Isometry3f L = T;
        L.translate(
            Eigen::Vector3f(float(sx) * (0.5f * a - 0.03f), float(sy) * (0.5f * a - 0.03f), 0));
        w.mesh.add_cylinder(L, legr, float(sh - 0.04), 8, sf);
      }
    finish(w);
  }

  void mesh(const YAML::Node& n, World& w) {
    only_keys(
        n, "mesh",
        {"file", "position", "yaw_deg", "scale", "material", "reflectivity", "category", "name"});
    if (!n["file"]) fail(n, "file", "missing required key");
    const std::string rel = n["file"].as<std::string>();
    const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(base_) / rel;
    TriangleMesh m;
    std::string why;
    if (!load_mesh_file(p.string(), m, &why)) fail(n["file"], "file", why);
    const auto pos = vec(n, "position", 3, 3, std::vector<double>{0, 0, 0});
    const double scale = num(n, "scale", 1.0, true), yaw = num(n, "yaw_deg", 0.0) * kDeg;
    const Surface sf = begin(w, n, "mesh", SurfaceKind::Mesh, Material::Metal, std::nullopt);
    w.mesh.append(m, pose(pos[0], pos[1], pos[2], yaw), float(scale), sf);
    finish(w);
  }

  void dummy(const YAML::Node& n, World& w) {
    only_keys(n, "dummy", {"pose", "length", "material", "reflectivity", "category", "name"});
    if (w.dummy) fail(n, "dummy", "only one dummy per world");
    const auto p = vec(n, "pose", 3, 3);
    const double L = num(n, "length", 1.75, true), s = L / 1.75;
    const Surface sf =
        begin(w, n, "dummy", SurfaceKind::Dummy, Material::SkinClothing, Category::Target);
    const auto T = pose(p[0], p[1], 0, p[2] * kDeg);
    // Lying on its back along +x (head at +x): legs, torso, arms, head. Sizes scale with length.
    auto part = [&](double x, double y, double sx, double sy, double sz) {
      Eigen::Isometry3f P = T;
      P.translate(Eigen::Vector3f(float(x * s), float(y * s), float(0.5 * sz * s)));
      w.mesh.add_box(P, Eigen::Vector3f(float(sx * s), float(sy * s), float(sz * s)), sf);
    };
    part(-0.44, 0.09, 0.86, 0.15, 0.15);   // left leg
    part(-0.44, -0.09, 0.86, 0.15, 0.15);  // right leg
    part(0.27, 0, 0.58, 0.38, 0.22);       // torso
    part(0.22, 0.25, 0.56, 0.09, 0.09);    // left arm
    part(0.22, -0.25, 0.56, 0.09, 0.09);   // right arm
    w.mesh.add_sphere(T * Eigen::Vector3f(float(0.70 * s), 0, float(0.11 * s)), float(0.11 * s), 12,
                      8, sf);
    finish(w);
    DummyInfo d;
    d.pose = {p[0], p[1], p[2] * kDeg};
    // Bounding box spans x in [-0.87, 0.81]*s (feet to top of head), y +-0.295*s, z [0, 0.22*s].
    d.centroid = T.cast<double>() * Eigen::Vector3d(0.5 * (-0.87 + 0.81) * s, 0, 0.11 * s);
    d.extent = Eigen::Vector3d(1.68 * s, 0.59 * s, 0.22 * s);
    w.dummy = d;
  }

  World parse(const YAML::Node& root) {
    World w;
    w.source = src_;
    only_keys(root, "world",
              {"name", "description", "floor", "ceiling", "boundary_walls", "start", "stations",
               "objects"});
    w.name = root["name"] ? root["name"].as<std::string>() : fs::path(src_).stem().string();
    // Floor: a rectangle at z = 0 (always present; robots and the reference need it).
    const YAML::Node fl = root["floor"];
    if (!fl) fail(root, "floor", "missing required key");
    only_keys(fl, "floor", {"x", "y", "material", "reflectivity", "category", "name"});
    const auto fx = vec(fl, "x", 2, 2), fy = vec(fl, "y", 2, 2);
    if (fx[1] <= fx[0] || fy[1] <= fy[0])
      fail(fl, "floor", "x/y must be [min, max] with max > min");
    w.floor_extent =
        Eigen::AlignedBox2d(Eigen::Vector2d(fx[0], fy[0]), Eigen::Vector2d(fx[1], fy[1]));
    const Surface fs_ = begin(w, fl, "floor", SurfaceKind::Floor, Material::Floor, Category::Floor);
    auto P = [](double x, double y, double z) {
      return Eigen::Vector3f(float(x), float(y), float(z));
    };
    w.mesh.add_quad(P(fx[0], fy[0], 0), P(fx[1], fy[0], 0), P(fx[1], fy[1], 0), P(fx[0], fy[1], 0),
                    fs_);
    finish(w);
    if (const YAML::Node ce =
            root["ceiling"]) {  // a height, or {height, material, reflectivity, ...}
      YAML::Node params(YAML::NodeType::Map);
      if (ce.IsMap()) {
        only_keys(ce, "ceiling", {"height", "material", "reflectivity", "category", "name"});
        w.ceiling_height = num(ce, "height", {}, true);
        params = ce;
      } else {
        w.ceiling_height = num(root, "ceiling", {}, true);
      }
      const double h = w.ceiling_height;
      // Painted plaster or white acoustic tiles: the wall material.
      const Surface cs =
          begin(w, params, "ceiling", SurfaceKind::Ceiling, Material::Wall, Category::Ceiling);
      w.mesh.add_quad(P(fx[0], fy[0], h), P(fx[0], fy[1], h), P(fx[1], fy[1], h),
                      P(fx[1], fy[0], h), cs);
      finish(w);
    }
    if (const YAML::Node bw = root["boundary_walls"]) {
      only_keys(bw, "boundary_walls",
                {"height", "thickness", "material", "reflectivity", "category", "name"});
      const double h = num(bw, "height", w.ceiling_height > 0 ? w.ceiling_height : 2.5, true),
                   t = num(bw, "thickness", 0.1, true);
      const Surface s =
          begin(w, bw, "boundary_walls", SurfaceKind::Wall, Material::Wall, Category::Wall);
      const float cx = float(0.5 * (fx[0] + fx[1])), cy = float(0.5 * (fy[0] + fy[1]));
      const float lx = float(fx[1] - fx[0]), ly = float(fy[1] - fy[0]);
      auto B = [&](float x, float y, float sx, float sy) {
        w.mesh.add_box(pose(x, y, 0.5 * h, 0), Eigen::Vector3f(sx, sy, float(h)), s);
      };
      B(cx, float(fy[0] - 0.5 * t), lx + 2 * float(t), float(t));
      B(cx, float(fy[1] + 0.5 * t), lx + 2 * float(t), float(t));
      B(float(fx[0] - 0.5 * t), cy, float(t), ly);
      B(float(fx[1] + 0.5 * t), cy, float(t), ly);
      finish(w);
    }
    const auto st = vec(root, "start", 3, 3, std::vector<double>{0, 0, 0});
    w.start = {st[0], st[1], st[2] * kDeg};
    if (const YAML::Node ss = root["stations"]) {
      if (!ss.IsSequence()) fail(ss, "stations", "expected a list of [x, y, z]");
      for (std::size_t i = 0; i < ss.size(); ++i) {
        if (!ss[i].IsSequence() || ss[i].size() != 3)
          fail(ss[i], "stations", "each station is [x, y, z]");
        w.stations.emplace_back(ss[i][0].as<double>(), ss[i][1].as<double>(),
                                ss[i][2].as<double>());
      }
    }
    if (const YAML::Node objs = root["objects"]) {
      if (!objs.IsSequence())
        fail(objs, "objects", "expected a list of one-key maps like '- box: {...}'");
      for (const auto& o : objs) object(o, w);
    }
    return w;
  }

  void object(const YAML::Node& o, World& w) {
    if (!o.IsMap() || o.size() != 1)
      fail(o, "objects", "each entry is a one-key map like '- box: {...}'");
    const auto kv = *o.begin();
    const std::string type = kv.first.as<std::string>();
    const YAML::Node n = kv.second;
    if (!n.IsMap()) fail(kv.first, type, "expected a map of parameters");
    if (type == "box")
      box(n, w);
    else if (type == "cylinder")
      cylinder(n, w);
    else if (type == "wall")
      wall(n, w);
    else if (type == "ramp")
      ramp(n, w);
    else if (type == "table")
      table(n, w);
    else if (type == "chair")
      chair(n, w);
    else if (type == "mesh")
      mesh(n, w);
    else if (type == "dummy")
      dummy(n, w);
    else
      fail(kv.first, type,
           "unknown primitive (valid: box, chair, cylinder, dummy, mesh, ramp, table, wall)");
  }

 private:
  std::string src_, base_;
  bool auto_category_{false};
};

}  // namespace

World World::parse(const std::string& yaml_text, const std::string& source_name,
                   const std::string& base_dir) {
  Parser p(source_name, base_dir);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw WorldError(source_name + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap())
    throw WorldError(source_name + ": a world file is a YAML map (name, floor, objects, ...)");
  try {
    return p.parse(root);
  } catch (const YAML::Exception& e) {  // conversion errors not caught above
    throw WorldError(source_name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

World World::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldError(path + ": cannot open world file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path, fs::path(path).parent_path().string());
}

std::string World::resolve(const std::string& name, const std::string& config_dir) {
  if (name.empty()) return "";
  std::vector<fs::path> cands;
  const fs::path p(name);
  auto add = [&](const fs::path& base) {
    cands.push_back(base / p);
    if (!p.has_extension()) cands.push_back(base / (name + ".yaml"));
  };
  if (p.is_absolute()) {
    cands.push_back(p);
  } else {
    if (!config_dir.empty()) add(config_dir);
    add(fs::current_path());
    if (const char* env = std::getenv("PERAL_SOURCE_DIR")) add(fs::path(env) / "config" / "worlds");
    add(fs::path(PERAL_SOURCE_DIR) / "config" / "worlds");
    add(fs::path(PERAL_SOURCE_DIR) / "config");
  }
  std::error_code ec;
  for (const auto& c : cands)
    if (fs::is_regular_file(c, ec)) return c.string();
  return "";
}

}  // namespace peral::sim
