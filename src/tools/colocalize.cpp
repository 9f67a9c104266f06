// colocalize: offline co-localization of two LiDAR scans (paper §IV-B), no roscore.
//   colocalize --source a.pcd|a.ply|a.bin --target b.pcd|b.ply|b.bin [--init x,y,z,yaw]
//              [--max-range 60] [--voxel 0.4] [--feature-voxel 1.0]
// Prints the 4 x 4 T_target_source (p_target = T · p_source), the fitness (mean squared inlier
// distance [m^2]), the inlier fraction and the time. Exit 0 when aligned, 1 when the alignment
// is refused (the reason is printed) or a scan file cannot be read, 2 on a bad command line.
// `.bin` is KITTI (float32 x, y, z, i).
#include "marsupial_explorer/common/cloud_file.h"
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/handoff/scan_colocalizer.h"

#include <boost/program_options.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace po = boost::program_options;

namespace {

/// The usable points of a scan file (common/cloud_file.h: .pcd, .ply or KITTI .bin).
std::vector<me::Vec3f> loadScan(const std::string& path) {
  me::CloudFile f = me::loadCloudFile(path);
  if (f.dropped() > 0) {
    std::cout << path << ": " << f.dropped_nonfinite << " non-finite and "
              << f.dropped_out_of_bounds << " out-of-bounds points dropped\n";
  }
  return std::move(f.points);
}

me::Transform parseInit(const std::string& text) {
  std::istringstream in(text);
  double v[4];
  char sep[3] = {0, 0, 0};
  if (!(in >> v[0] >> sep[0] >> v[1] >> sep[1] >> v[2] >> sep[2] >> v[3]) || !in.eof() ||
      sep[0] != ',' || sep[1] != ',' || sep[2] != ',' ||
      !std::isfinite(v[0] + v[1] + v[2] + v[3])) {
    throw me::ConfigError("--init", "= '" + text + "' must be x,y,z,yaw (metres, radians)");
  }
  return me::makeTransformXyzYaw(v[0], v[1], v[2], v[3]);
}

int run(const po::variables_map& vm) {
  me::ScanColocalizerConfig config;
  config.max_range_m = vm["max-range"].as<double>();
  config.voxel_size_m = vm["voxel"].as<double>();
  config.feature_voxel_size_m = vm["feature-voxel"].as<double>();
  const me::ScanColocalizer colocalizer(config);
  std::optional<me::Transform> init;
  if (vm.count("init")) init = parseInit(vm["init"].as<std::string>());
  const auto source = loadScan(vm["source"].as<std::string>());
  const auto target = loadScan(vm["target"].as<std::string>());
  const me::ColocalizationResult r = colocalizer.align(source, target, init);
  std::cout << "T_target_source =\n" << std::fixed << std::setprecision(6);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) std::cout << (j ? " " : "") << r.T_target_source.matrix()(i, j);
    std::cout << "\n";
  }
  std::cout << "fitness " << r.fitness << " m^2\ninlier_fraction " << r.inlier_fraction << "\nrmse "
            << r.rmse_m << " m\ntime " << std::setprecision(3) << r.time_s << " s (features "
            << r.features_time_s << ", ransac " << r.ransac_time_s << ", refine " << r.refine_time_s
            << ")\n"
            << r.message << std::endl;
  return r.success ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts(
      "colocalize: align two LiDAR scans, print T_target_source (4 x 4), fitness and time.\n"
      "Exit 0 aligned, 1 refused or unreadable scan, 2 bad command line. Options");
  const me::ScanColocalizerConfig d;
  opts.add_options()("help,h", "this help")("source", po::value<std::string>(),
                                            "scan to move: .pcd, .ply or KITTI .bin")(
      "target", po::value<std::string>(), "scan to align onto: .pcd, .ply or KITTI .bin")(
      "init", po::value<std::string>(),
      "x,y,z,yaw initial guess of T_target_source (skips features)")(
      "max-range", po::value<double>()->default_value(d.max_range_m), "range crop [m]")(
      "voxel", po::value<double>()->default_value(d.voxel_size_m), "refinement grid [m], >= 0.05")(
      "feature-voxel", po::value<double>()->default_value(d.feature_voxel_size_m),
      "feature grid [m], >= 0.05");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << std::endl;
      return 0;
    }
    if (!vm.count("source") || !vm.count("target")) {
      throw std::runtime_error("--source and --target are required (see --help)");
    }
    return run(vm);
  } catch (const me::CloudFileError& e) {
    std::cerr << "colocalize: " << e.what() << std::endl;
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "colocalize: " << e.what() << std::endl;
    return 2;
  }
}
