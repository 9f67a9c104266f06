// make_bag: drives the simulated ground robot through a synthetic world and writes a deterministic
// ROS bag (LiDAR, RGB-D, odometry, TF, ground truth; docs/sim.md). No roscore needed.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/ros/sim_bag_writer.h"
#include "marsupial_explorer/sim/world.h"

#include <boost/program_options.hpp>

#include <chrono>
#include <iostream>

namespace po = boost::program_options;

int main(int argc, char** argv) {
  me::SimBagConfig c;
  std::string world;
  // Signed, so "-1" is refused rather than wrapped to 2^64 - 1 by the unsigned parser.
  std::int64_t seed = static_cast<std::int64_t>(c.seed);
  po::options_description opts(
      "make_bag --world <name|file.yaml> --out <run.bag> [options]\n"
      "Writes a deterministic bag of the Husky driving a route through a synthetic world:\n"
      "/ground/lidar/points, /ground/camera/..., /ground/odom, /tf, /tf_static, /ground_truth/...\n"
      "(same seed -> byte-identical bag)");
  opts.add_options()("help,h", "print this help")(
      "world", po::value(&world), "world name (config/worlds/<name>.yaml) or YAML path")(
      "route", po::value(&c.route)->default_value(c.route),
      "'auto' (the world's route) or a route YAML file (waypoints, speed_mps)")(
      "duration", po::value(&c.duration_s)->default_value(c.duration_s), "seconds")(
      "seed", po::value(&seed)->default_value(seed), "noise seed, >= 0")("out", po::value(&c.out),
                                                                         "output bag")(
      "speed", po::value(&c.speed_mps)->default_value(c.speed_mps), "m/s (if the route has none)")(
      "compression", po::value(&c.compression)->default_value(c.compression), "none, lz4 or bz2")(
      "odom-scale-noise", po::value(&c.odom_scale_noise)->default_value(0.0),
      "odometry drift: sigma of the per-step scale error")(
      "odom-yaw-noise", po::value(&c.odom_yaw_noise_rad_per_m)->default_value(0.0),
      "odometry drift: yaw sigma per sqrt(metre) [rad]")(
      "start-time", po::value(&c.start_time_s)->default_value(c.start_time_s),
      "stamp of the first message [s]");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    if (world.empty() || c.out.empty()) {
      std::cerr << "make_bag: --world and --out are required (see make_bag --help)\n";
      return 2;
    }
    if (seed < 0) {
      std::cerr << "make_bag: --seed " << seed << " must be >= 0\n";
      return 2;
    }
    c.seed = static_cast<std::uint64_t>(seed);
    c.world_file = me::resolveWorldFile(world, ME_WORLDS_DIR);
    // A progress line every few seconds: a 60 s bag takes minutes to render.
    auto last = std::chrono::steady_clock::now();
    const me::SimBagStats stats = me::writeSimBag(c, [&](double t_s, const me::SimBagStats&) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::seconds(5)) return;
      last = now;
      std::cout << "make_bag: " << static_cast<int>(t_s) << " of " << c.duration_s << " s written"
                << std::endl;
    });
    std::cout << "make_bag: wrote " << c.out << " (" << c.duration_s << " s, route "
              << stats.route_length_m << " m, driven " << stats.distance_driven_m << " m)\n";
    for (const auto& [topic, n] : stats.messages) std::cout << "  " << topic << ": " << n << "\n";
    return 0;
  } catch (const po::error& e) {
    std::cerr << "make_bag: " << e.what() << " (see make_bag --help)\n";
    return 2;
  } catch (const me::ConfigError& e) {
    std::cerr << "make_bag: invalid argument: " << e.what() << " (see make_bag --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "make_bag: error: " << e.what() << "\n(see make_bag --help)\n";
    return 1;
  }
}
