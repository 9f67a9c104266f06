// terrain_risk: offline elevation map and geometric traversability of a whole cloud file.
//   terrain_risk --cloud in.pcd|in.ply|in.bin --config config/ground/elevation.yaml
//                [--resolution 0.03] [--extent auto|cx,cy,size] [--band GROUND_Z]
//                [--set name=value]... --out grid.pcd [--png grid.png]
// Writes every known cell as a PCD point (x y z slope roughness step risk traversability) and
// optionally a colour PNG (T^g red → green, grey unknown risk, black no height). No roscore.
#include "marsupial_explorer/common/atomic_file.h"
#include "marsupial_explorer/common/cloud_file.h"
#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/scoped_timer.h"
#include "marsupial_explorer/elevation/cloud_map.h"

#define PCL_NO_PRECOMPILE
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <boost/program_options.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <iostream>
#include <sstream>

struct EIGEN_ALIGN16 TerrainCellPoint {
  PCL_ADD_POINT4D;
  float slope;
  float roughness;
  float step;
  float risk;
  float traversability;
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};
POINT_CLOUD_REGISTER_POINT_STRUCT(
    TerrainCellPoint,
    (float, x, x)(float, y, y)(float, z, z)(float, slope, slope)(float, roughness, roughness)(
        float, step, step)(float, risk, risk)(float, traversability, traversability))

namespace po = boost::program_options;

namespace {

me::CloudExtent parseExtent(const std::string& text) {
  me::CloudExtent e;
  if (text == "auto") return e;
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  e.automatic = false;
  if (!(in >> e.center_x_m >> c1 >> e.center_y_m >> c2 >> e.size_m) || c1 != ',' || c2 != ',' ||
      !in.eof() || !(e.size_m > 0.0) || !std::isfinite(e.center_x_m) ||
      !std::isfinite(e.center_y_m)) {
    throw me::ConfigError("--extent",
                          "= '" + text + "' must be 'auto' or cx,cy,size with size > 0");
  }
  return e;
}

void writePng(const me::TraversabilityGrid& g, const std::string& path) {
  cv::Mat img(g.geometry.size_y, g.geometry.size_x, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int iy = 0; iy < g.geometry.size_y; ++iy) {
    for (int ix = 0; ix < g.geometry.size_x; ++ix) {
      const std::size_t i = g.index(ix, iy);
      if (std::isnan(g.elevation[i])) continue;
      const me::Rgb c = me::traversabilityColor(g.traversability[i]);
      img.at<cv::Vec3b>(g.geometry.size_y - 1 - iy, ix) =  // +y up
          cv::Vec3b(static_cast<uchar>(255 * c.b), static_cast<uchar>(255 * c.g),
                    static_cast<uchar>(255 * c.r));
    }
  }
  const std::string error = me::writeFileAtomically(path, [&img](const std::string& temp) {
    return cv::imwrite(temp, img) ? std::string() : std::string("cv::imwrite failed");
  });
  if (!error.empty()) throw std::runtime_error("PNG not written: " + error);
}

int run(const po::variables_map& vm) {
  me::ElevationParams params;
  if (vm.count("config")) me::loadParametersYaml(vm["config"].as<std::string>(), &params);
  if (vm.count("set")) {
    for (const std::string& kv : vm["set"].as<std::vector<std::string>>()) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw me::ConfigError("--set", "'" + kv + "' must be name=value");
      }
      me::setParameter(&params, kv.substr(0, eq), kv.substr(eq + 1));
    }
  }
  if (vm.count("resolution")) params.map.resolution_m = vm["resolution"].as<double>();
  const me::CloudExtent extent = parseExtent(vm["extent"].as<std::string>());
  std::optional<double> band;
  if (vm.count("band")) band = vm["band"].as<double>();

  const me::CloudFile cloud = me::loadCloudFile(vm["cloud"].as<std::string>());
  const std::vector<me::Vec3f>& points = cloud.points;
  me::TimingStats timing;
  me::ScopedTimer timer(&timing);
  const me::CloudMap cm = me::buildMapFromCloud(points, params, extent, band);
  const double seconds = timer.stop();
  me::TraversabilityGrid grid;
  cm.map->toGrid(&grid);

  pcl::PointCloud<TerrainCellPoint> out;
  std::size_t traversable = 0, known_t = 0;
  for (int iy = 0; iy < grid.geometry.size_y; ++iy) {
    for (int ix = 0; ix < grid.geometry.size_x; ++ix) {
      const std::size_t i = grid.index(ix, iy);
      if (std::isnan(grid.elevation[i])) continue;
      const me::Vec2d c = grid.geometry.cellCenter(ix, iy);
      TerrainCellPoint p;
      p.x = static_cast<float>(c.x());
      p.y = static_cast<float>(c.y());
      p.z = grid.elevation[i];
      p.data[3] = 1.f;
      p.slope = grid.slope_rad[i];
      p.roughness = grid.roughness_m[i];
      p.step = grid.step_m[i];
      p.risk = grid.risk[i];
      p.traversability = grid.traversability[i];
      if (!std::isnan(p.traversability)) {
        ++known_t;
        traversable += p.traversability > 0.f;
      }
      out.push_back(p);
    }
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = false;
  const std::string out_path = vm["out"].as<std::string>();
  if (out.empty()) {
    std::cerr << "terrain_risk: no cell received a point; nothing to write\n";
    return 1;
  }
  // PCL's writer throws or returns < 0 on failure; either way the old file stays.
  const std::string error = me::writeFileAtomically(out_path, [&out](const std::string& temp) {
    return pcl::io::savePCDFileBinary(temp, out) < 0
               ? std::string("pcl::io::savePCDFileBinary failed")
               : std::string();
  });
  if (!error.empty()) throw std::runtime_error("PCD not written: " + error);
  if (vm.count("png")) writePng(grid, vm["png"].as<std::string>());
  std::cout << "terrain_risk: " << points.size() << " points (" << cloud.dropped_nonfinite
            << " non-finite and " << cloud.dropped_out_of_bounds
            << " beyond 1e6 m dropped on reading; " << cm.stats.fused << " fused, "
            << cm.stats.outside_band << " outside band, " << cm.stats.gated << " gated) -> "
            << grid.geometry.size_x << " x " << grid.geometry.size_y << " cells at "
            << grid.geometry.resolution_m << " m, " << out.size() << " known, " << known_t
            << " with T^g, " << traversable << " traversable; " << seconds * 1e3 << " ms; wrote "
            << out_path << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts(
      "terrain_risk: elevation map, slope / roughness / step, risk R and T^g of a cloud "
      "(paper §III-A)\nOptions");
  opts.add_options()("help,h", "print this help")(
      "cloud", po::value<std::string>(), "input cloud, .pcd, .ply or KITTI .bin (map frame, z up)")(
      "config", po::value<std::string>(), "YAML parameters (e.g. config/ground/elevation.yaml)")(
      "resolution", po::value<double>(), "cell size [m] (overrides resolution_m)")(
      "extent", po::value<std::string>()->default_value("auto"),
      "auto (the cloud's xy bounds) or cx,cy,size [m]")(
      "band", po::value<double>(),
      "apply the height band around this ground height [m] (default: no band)")(
      "set", po::value<std::vector<std::string>>()->composing(),
      "override a parameter: name=value (repeatable; s_crit/r_crit/h_crit accepted)")(
      "out", po::value<std::string>(),
      "output PCD: x y z slope roughness step risk traversability")(
      "png", po::value<std::string>(), "optional colour PNG of T^g (+y up)");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "terrain_risk: " << e.what() << "\n" << opts << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opts
              << "\nExample: terrain_risk --cloud in.pcd --config "
                 "config/ground/elevation.yaml --resolution 0.05 --set h_crit=0.12 "
                 "--out grid.pcd --png grid.png\n";
    return 0;
  }
  if (!vm.count("cloud") || !vm.count("out")) {
    std::cerr << "terrain_risk: --cloud and --out are required (see --help)\n";
    return 2;
  }
  try {
    return run(vm);
  } catch (const me::ConfigError& e) {
    std::cerr << "terrain_risk: invalid configuration: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "terrain_risk: " << e.what() << "\n";
    return 1;
  }
}
