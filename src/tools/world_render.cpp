// world_render: draws a top-down picture of a synthetic world (terrain classes, heights, the
// ground robot's reachable set and deployment boundary) to a PNG. No roscore needed.
#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/top_down_render.h"
#include "marsupial_explorer/sim/world.h"

#include <boost/program_options.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <iostream>

namespace po = boost::program_options;

namespace {

cv::Point toPixel(const me::TopDownImage& img, const me::Vec2d& p) {
  return {static_cast<int>((p.x() - img.origin_m.x()) / img.resolution_m),
          static_cast<int>((img.origin_m.y() - p.y()) / img.resolution_m)};
}

void drawLegend(cv::Mat& bgr) {
  const char* names[] = {"untraversable", "undesirable", "rough", "optimal"};
  int y = 16;
  for (int i = 0; i < me::kNumTerrainClasses; ++i, y += 16) {
    const auto c = me::terrainClassColor(static_cast<me::TerrainClass>(i));
    cv::rectangle(bgr, {6, y - 10}, {18, y}, cv::Scalar(c[2], c[1], c[0]), cv::FILLED);
    cv::putText(bgr, names[i], {22, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {255, 255, 255}, 1,
                cv::LINE_AA);
  }
  cv::putText(bgr, "brighter = higher, hatched = floor below, magenta = deployment boundary",
              {6, y}, cv::FONT_HERSHEY_SIMPLEX, 0.35, {255, 255, 255}, 1, cv::LINE_AA);
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts(
      "world_render --world <name|file.yaml> --out <file.png> [options]\n"
      "Draws a synthetic world top-down: terrain class colours, height shading, the route,\n"
      "the start, and (default) the ground robot's reachable set and deployment boundary");
  std::string world_arg, out;
  double resolution = 0.1, max_z = 1e9;
  bool no_reach = false;
  opts.add_options()("help,h", "print this help")(
      "world", po::value(&world_arg), "world name (config/worlds/<name>.yaml) or YAML path")(
      "out", po::value(&out), "output PNG file")(
      "resolution", po::value(&resolution)->default_value(0.1), "metres per pixel")(
      "max-z", po::value(&max_z), "ignore floors above this height [m]")(
      "no-reach", po::bool_switch(&no_reach), "do not compute and draw reachability");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    if (world_arg.empty() || out.empty())
      throw std::runtime_error("--world and --out are required");
    if (!(resolution > 0.0)) throw std::runtime_error("--resolution must be > 0");
    const me::World world = me::World::fromYamlFile(me::resolveWorldFile(world_arg, ME_WORLDS_DIR));
    me::ReachabilityMap reach;
    if (!no_reach) {
      const me::Reachability r(me::RobotModel::husky().reachabilityConfig(resolution));
      reach = r.compute(world, world.info().start_W);
    }
    me::TopDownConfig cfg;
    cfg.resolution_m = resolution;
    cfg.max_floor_z_m = max_z;
    const me::TopDownImage img = me::renderTopDown(world, cfg, no_reach ? nullptr : &reach);
    cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const auto& route = world.info().route;
    for (std::size_t i = 1; i < route.size(); ++i) {
      cv::line(bgr, toPixel(img, route[i - 1]), toPixel(img, route[i]), {255, 255, 255}, 1,
               cv::LINE_AA);
    }
    cv::circle(bgr, toPixel(img, world.info().start_W.head<2>()), 4, {0, 255, 255}, cv::FILLED);
    drawLegend(bgr);
    cv::putText(bgr,
                world.info().name + "  (1 px = " + std::to_string(resolution).substr(0, 4) + " m)",
                {6, bgr.rows - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
    if (!cv::imwrite(out, bgr)) throw std::runtime_error("cannot write '" + out + "'");
    std::cout << "world_render: wrote " << out << " (" << img.width << "x" << img.height << ")";
    if (!no_reach) {
      std::cout << ", reachable cells " << reach.count(me::ReachabilityMap::State::kReachable)
                << ", boundary cells " << reach.deployment_boundary_W.size();
    }
    std::cout << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "world_render: error: " << e.what() << "\n(see world_render --help)\n";
    return 1;
  }
}
