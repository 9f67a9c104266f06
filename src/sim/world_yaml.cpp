// World::fromYamlFile / fromYamlString: the world file format of docs/worlds.md.
#include "marsupial_explorer/sim/world.h"
#include "marsupial_explorer/sim/world_builder.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace me {
namespace {

/// A YAML map with its key path, for error messages naming the file and key; rejects unknown keys.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (!node_.IsMap()) fail(path_.empty() ? "(top level)" : path_, "must be a map");
  }
  ~MapReader() noexcept(false) {
    if (std::uncaught_exceptions() > 0) return;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) {  // e.g. `[1, 2]: x`: no key of the format is a list or a map
        fail(
            path_.empty() ? "(top level)" : path_,
            "has a key that is not a name (line " + std::to_string(kv.first.Mark().line + 1) + ")");
      }
      const std::string key = kv.first.as<std::string>();
      if (!read_.count(key)) fail(child(key), "is not a known key");
    }
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  template <typename T>
  T get(const std::string& key) {
    read_.insert(key);
    if (!node_[key]) fail(child(key), "is missing");
    return as<T>(node_[key], child(key));
  }
  template <typename T>
  T get(const std::string& key, const T& fallback) {
    read_.insert(key);
    if (!node_[key]) return fallback;
    return as<T>(node_[key], child(key));
  }
  double positive(const std::string& key) { return checked(key, get<double>(key), 0.0, false); }
  double positive(const std::string& key, double fallback) {
    return checked(key, get<double>(key, fallback), 0.0, false);
  }
  double nonNegative(const std::string& key, double fallback) {
    return checked(key, get<double>(key, fallback), 0.0, true);
  }
  Vec3d vec3(const std::string& key) { return vec<3>(key); }
  Vec2d vec2(const std::string& key) { return vec<2>(key); }
  Material material(const std::string& key, Material fallback) {
    read_.insert(key);
    if (!node_[key]) return fallback;
    const std::string name = as<std::string>(node_[key], child(key));
    const auto m = materialFromName(name);
    if (!m) {
      std::string all;
      for (const auto& n : materialNames()) all += (all.empty() ? "" : ", ") + n;
      fail(child(key), "= '" + name + "' is not a material (one of: " + all + ")");
    }
    return *m;
  }
  /// The sequence under key (empty if absent); each element with its path.
  std::vector<std::pair<YAML::Node, std::string>> seq(const std::string& key) {
    read_.insert(key);
    std::vector<std::pair<YAML::Node, std::string>> out;
    if (!node_[key]) return out;
    if (!node_[key].IsSequence()) fail(child(key), "must be a list");
    for (std::size_t i = 0; i < node_[key].size(); ++i) {
      out.emplace_back(node_[key][i], child(key) + "[" + std::to_string(i) + "]");
    }
    return out;
  }
  std::vector<Vec2d> points2(const std::string& key) {
    std::vector<Vec2d> out;
    for (const auto& [n, path] : seq(key)) out.push_back(asVec<2>(n, path));
    return out;
  }
  std::vector<Vec3d> points3(const std::string& key) {
    std::vector<Vec3d> out;
    for (const auto& [n, path] : seq(key)) out.push_back(asVec<3>(n, path));
    return out;
  }
  std::string child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error("world file '" + file_ + "': key '" + key + "' " + what);
  }
  const std::string& file() const { return file_; }

 private:
  template <typename T>
  T as(const YAML::Node& n, const std::string& path) const {
    try {
      const T v = n.as<T>();
      if constexpr (std::is_floating_point<T>::value) {
        if (!std::isfinite(v)) fail(path, "must be a finite number");
      }
      return v;
    } catch (const YAML::Exception&) {
      fail(path, "has the wrong type (line " + std::to_string(n.Mark().line + 1) + ")");
    }
  }
  template <int N>
  Eigen::Matrix<double, N, 1> asVec(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || n.size() != N) {
      fail(path, "must be a list of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = as<double>(n[i], path + "[" + std::to_string(i) + "]");
    return v;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(const std::string& key) {
    read_.insert(key);
    if (!node_[key]) fail(child(key), "is missing");
    return asVec<N>(node_[key], child(key));
  }
  double checked(const std::string& key, double v, double lo, bool inclusive) const {
    if (inclusive ? v < lo : v <= lo) {
      fail(child(key), "= " + std::to_string(v) + " must be " + (inclusive ? ">= " : "> ") +
                           std::to_string(lo));
    }
    return v;
  }

  YAML::Node node_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> read_;
};

constexpr double kDeg = M_PI / 180.0;

void readTunnels(MapReader& top, WorldBuilder& b) {
  std::vector<TunnelSpec> tunnels;
  for (const auto& [node, path] : top.seq("tunnels")) {
    MapReader r(node, path, top.file());
    TunnelSpec t;
    t.name = r.get<std::string>("name", path);
    t.points = r.points3("points");
    if (t.points.size() < 2) r.fail(r.child("points"), "needs at least 2 points");
    t.width_m = r.positive("width_m");
    t.height_m = r.positive("height_m");
    t.wall_roughness_m = r.nonNegative("wall_roughness_m", 0.0);
    if (t.wall_roughness_m > 0.25 * t.width_m) {
      r.fail(r.child("wall_roughness_m"), "must be <= width_m / 4");
    }
    t.floor = r.material("floor_material", Material::kDirt);
    t.walls = r.material("wall_material", Material::kRock);
    tunnels.push_back(std::move(t));
  }
  try {
    b.addTunnels(tunnels);
  } catch (const std::invalid_argument& e) {  // e.g. too long to build its rough walls
    top.fail("tunnels", e.what());
  }
}

void readVolumes(MapReader& top, WorldBuilder& b) {
  for (const auto& [node, path] : top.seq("junctions")) {
    MapReader r(node, path, top.file());
    const Vec3d c = r.vec3("center");
    const double radius = r.positive("radius_m"), height = r.positive("height_m");
    b.world().addCarve(Primitive::cylinder(c + Vec3d(0, 0, 0.5 * height), radius, 0.5 * height),
                       r.material("floor_material", Material::kDirt),
                       r.material("wall_material", Material::kRock));
  }
  for (const auto& [node, path] : top.seq("chambers")) {
    MapReader r(node, path, top.file());
    r.get<std::string>("name", "");
    const Vec3d lo = r.vec3("min"), hi = r.vec3("max");
    if (!((hi - lo).array() > 0.0).all()) r.fail(r.child("max"), "must exceed min on every axis");
    b.world().addCarve(
        Primitive::box(0.5 * (lo + hi), 0.5 * (hi - lo), r.get<double>("yaw_deg", 0.0) * kDeg),
        r.material("floor_material", Material::kDirt),
        r.material("wall_material", Material::kRock));
  }
  for (const auto& [node, path] : top.seq("shafts")) {
    MapReader r(node, path, top.file());
    const Vec2d c = r.vec2("center");
    const double z0 = r.get<double>("z_min"), z1 = r.get<double>("z_max");
    if (!(z1 > z0)) r.fail(r.child("z_max"), "must exceed z_min");
    const Material walls = r.material("wall_material", Material::kRock);
    b.world().addCarve(Primitive::cylinder(Vec3d(c.x(), c.y(), 0.5 * (z0 + z1)),
                                           r.positive("radius_m"), 0.5 * (z1 - z0)),
                       r.material("floor_material", Material::kRock), walls);
  }
  for (const auto& [node, path] : top.seq("pits")) {
    MapReader r(node, path, top.file());
    r.get<std::string>("name", "");
    const Vec3d c = r.vec3("center");
    const Vec2d size = r.vec2("size");
    if (!(size.array() > 0.0).all()) r.fail(r.child("size"), "must be positive");
    const double depth = r.positive("depth_m");
    const double overlap = 0.05;  // reaches into the floor's free space so the volumes join
    b.world().addCarve(
        Primitive::box(Vec3d(c.x(), c.y(), c.z() + 0.5 * (overlap - depth)),
                       Vec3d(0.5 * size.x(), 0.5 * size.y(), 0.5 * (depth + overlap)),
                       r.get<double>("yaw_deg", 0.0) * kDeg),
        r.material("floor_material", Material::kRock),
        r.material("wall_material", Material::kRock));
  }
}

void readSolids(MapReader& top, WorldBuilder& b) {
  for (const auto& [node, path] : top.seq("stairs")) {
    MapReader r(node, path, top.file());
    StairsSpec s;
    s.start = r.vec3("start");
    s.yaw_rad = r.get<double>("yaw_deg", 0.0) * kDeg;
    s.rise_m = r.positive("rise_m");
    s.run_m = r.positive("run_m");
    s.count = r.get<int>("count");
    if (s.count < 1 || s.count > 200) r.fail(r.child("count"), "must be in [1, 200]");
    s.width_m = r.positive("width_m");
    s.landing_m = r.nonNegative("landing_m", 0.0);
    s.material = r.material("material", Material::kConcrete);
    b.addStairs(s);
  }
  for (const auto& [node, path] : top.seq("ramps")) {
    MapReader r(node, path, top.file());
    r.get<std::string>("name", "");
    const Vec3d foot = r.vec3("start");
    const double slope = r.get<double>("slope_deg");
    if (!(slope > 0.0 && slope < 80.0)) r.fail(r.child("slope_deg"), "must be in (0, 80)");
    b.world().addSolid(
        Primitive::ramp(foot, r.get<double>("yaw_deg", 0.0) * kDeg, slope * kDeg,
                        r.positive("length_m"), r.positive("width_m"), r.positive("base_m", 0.2)),
        r.material("material", Material::kDirt));
  }
  for (const auto& [node, path] : top.seq("rubble")) {
    MapReader r(node, path, top.file());
    const std::string shape = r.get<std::string>("shape");
    const Material m = r.material("material", Material::kRubble);
    if (shape == "box") {
      const Vec3d size = r.vec3("size");
      if (!(size.array() > 0.0).all()) r.fail(r.child("size"), "must be positive");
      b.world().addSolid(
          Primitive::box(r.vec3("center"), 0.5 * size, r.get<double>("yaw_deg", 0.0) * kDeg,
                         r.get<double>("pitch_deg", 0.0) * kDeg),
          m);
    } else if (shape == "boulder") {
      b.world().addSolid(Primitive::sphere(r.vec3("center"), r.positive("radius_m")), m);
    } else if (shape == "pillar") {
      const Vec3d base = r.vec3("center");
      const double h = r.positive("height_m");
      b.world().addSolid(
          Primitive::cylinder(base + Vec3d(0, 0, 0.5 * h), r.positive("radius_m"), 0.5 * h), m);
    } else {
      r.fail(r.child("shape"), "= '" + shape + "' must be one of: box, boulder, pillar");
    }
  }
}

void readMeta(MapReader& top, World& w) {
  World::Info& info = w.info();
  info.name = top.get<std::string>("name");
  info.description = top.get<std::string>("description", "");
  const int seed = top.get<int>("seed", 1);
  if (seed < 0) top.fail("seed", "must be >= 0");
  info.seed = static_cast<std::uint64_t>(seed);
  {
    MapReader r(top.get<YAML::Node>("start"), "start", top.file());
    info.start_W = r.vec3("position");
    info.start_yaw_rad = r.get<double>("yaw_deg", 0.0) * kDeg;
  }
  info.route = top.points2("route");
  for (const auto& [node, path] : top.seq("checkpoints")) {
    MapReader r(node, path, top.file());
    Checkpoint c;
    c.name = r.get<std::string>("name");
    c.position_W = r.vec3("position");
    c.ground_reachable = r.get<bool>("ground_reachable");
    info.checkpoints.push_back(c);
  }
  for (const auto& [node, path] : top.seq("patches")) {
    MapReader r(node, path, top.file());
    MaterialPatch p;
    p.name = r.get<std::string>("name", path);
    p.material = r.material("material", Material::kDirt);
    if (!r.has("material")) r.fail(r.child("material"), "is missing");
    p.polygon = r.points2("polygon");
    if (p.polygon.size() < 3) r.fail(r.child("polygon"), "needs at least 3 points");
    if (r.has("z_range")) {
      const Vec2d z = r.vec2("z_range");
      if (!(z.y() >= z.x())) r.fail(r.child("z_range"), "must be [min, max] with max >= min");
      p.z_min_m = z.x();
      p.z_max_m = z.y();
    }
    w.addPatch(p);
  }
}

World parse(const YAML::Node& root, const std::string& file, const World::Config& config) {
  World w(config);
  WorldBuilder b(&w);
  {
    MapReader top(root, "", file);
    readMeta(top, w);
    b.setSeed(w.info().seed);
    readTunnels(top, b);
    readVolumes(top, b);
    readSolids(top, b);
    b.finishWallBlocks();
    if (w.numCarves() == 0) {
      top.fail("tunnels", "(with junctions, chambers, shafts): the world carves no free space");
    }
  }
  w.info().source = file;
  try {
    w.finalize();
  } catch (const std::invalid_argument& e) {  // e.g. a volume too large for the grid
    throw std::runtime_error("world file '" + file + "': " + e.what());
  }
  auto onFloor = [&](const Vec3d& p) {
    for (const GroundLevel& g : w.groundLevels(p.x(), p.y())) {
      if (std::abs(g.z_m - p.z()) < 0.3) return true;
    }
    return false;
  };
  if (!onFloor(w.info().start_W)) {
    throw std::runtime_error("world file '" + file + "': key 'start.position' is not on a floor");
  }
  for (const Checkpoint& c : w.info().checkpoints) {
    if (!onFloor(c.position_W)) {
      throw std::runtime_error("world file '" + file + "': checkpoint '" + c.name +
                               "' (key 'checkpoints') is not within 0.3 m of a floor");
    }
  }
  return w;
}

}  // namespace

RouteFile readRouteFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error("route file '" + path + "': cannot be opened");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("route file '" + path + "': YAML syntax error at line " +
                             std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  RouteFile route;
  MapReader r(root, "", path);
  route.waypoints = r.points2("waypoints");
  if (route.waypoints.empty()) r.fail("waypoints", "needs at least 1 point");
  if (r.has("speed_mps")) route.speed_mps = r.positive("speed_mps");
  return route;
}

std::string resolveWorldFile(const std::string& arg, const std::string& worlds_dir) {
  auto exists = [](const std::string& p) { return static_cast<bool>(std::ifstream(p)); };
  if (exists(arg)) return arg;
  const bool is_path = arg.find('/') != std::string::npos ||
                       (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".yaml") == 0);
  if (!is_path && !arg.empty() && exists(worlds_dir + "/" + arg + ".yaml")) {
    return worlds_dir + "/" + arg + ".yaml";
  }
  throw std::runtime_error("world '" + arg + "' is neither a file nor a world in " + worlds_dir +
                           " (shipped: stairs_gallery, tunnel_junction, mixed_terrain)");
}

World World::fromYamlString(const std::string& yaml, const std::string& source,
                            const Config& config) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("world file '" + source + "': YAML syntax error at line " +
                             std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  try {
    return parse(root, source, config);
  } catch (const YAML::Exception& e) {  // whatever MapReader did not turn into a key's error
    throw std::runtime_error("world file '" + source + "': at line " +
                             std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

World World::fromYamlFile(const std::string& path, const Config& config) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("world file '" + path + "': cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return fromYamlString(ss.str(), path, config);
}

}  // namespace me
