// tsdf_integrate: scans (PCD, PLY, KITTI .bin, or PointCloud2 in a bag) → traversability TSDF, with
// timings per scan, memory, optional map / OctoMap files, and an OctoMap insertPointCloud
// comparison on the same scans (docs/trav_tsdf_node.md). No roscore needed.
#include "marsupial_explorer/common/cloud_file.h"
#include "marsupial_explorer/ros/trav_tsdf_node.h"
#include "marsupial_explorer/tsdf/map_io.h"
#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include <octomap/OcTree.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>
#include <boost/program_options.hpp>

#include <time.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace po = boost::program_options;

namespace {

/// Wall-clock and this thread's CPU time of a section, summed over sections. CPU time is the
/// figure to compare on a shared machine (wall time includes waiting for a core).
class SectionClock {
 public:
  void start() {
    wall0_ = now(CLOCK_MONOTONIC);
    cpu0_ = now(CLOCK_THREAD_CPUTIME_ID);
  }
  void stop() {
    last_wall_s_ = now(CLOCK_MONOTONIC) - wall0_;
    last_cpu_s_ = now(CLOCK_THREAD_CPUTIME_ID) - cpu0_;
    wall_s_ += last_wall_s_;
    cpu_s_ += last_cpu_s_;
  }
  double wallS() const { return wall_s_; }
  double cpuS() const { return cpu_s_; }
  double lastWallS() const { return last_wall_s_; }
  double lastCpuS() const { return last_cpu_s_; }

 private:
  static double now(clockid_t id) {
    timespec t{};
    clock_gettime(id, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  double wall0_ = 0.0, cpu0_ = 0.0, wall_s_ = 0.0, cpu_s_ = 0.0, last_wall_s_ = 0.0,
         last_cpu_s_ = 0.0;
};

struct Scan {
  std::string name;
  me::TsdfInputCloud cloud;
  std::optional<me::Transform> T_W_S;  //!< from the bag's TF; else --poses or the origin
};

/// A scan file through the shared loader (common/cloud_file.h); unusable points are dropped.
me::TsdfInputCloud readScanFile(const std::string& path) {
  me::CloudFile f = me::loadCloudFile(path);
  me::TsdfInputCloud c;
  c.rows = f.rows;
  c.cols = f.cols;
  c.points = std::move(f.points);
  c.nonfinite = f.dropped();
  return c;
}

/// One pose per line: "x y z qx qy qz qw" or 12 numbers (a KITTI 3 × 4 matrix, row-major).
std::vector<me::Transform> readPoses(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open poses file " + path);
  std::vector<me::Transform> out;
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    std::istringstream is(line);
    std::vector<double> v;
    for (double x; is >> x;) v.push_back(x);
    if (v.empty()) continue;
    me::Transform T = me::Transform::Identity();
    if (v.size() == 7) {
      const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      if (!(q.norm() > 1e-6))
        throw std::runtime_error(path + ":" + std::to_string(n) + ": zero quaternion");
      T.linear() = q.normalized().toRotationMatrix();
      T.translation() = me::Vec3d(v[0], v[1], v[2]);
    } else if (v.size() == 12) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) T.linear()(r, c) = v[4 * r + c];
        T.translation()[r] = v[4 * r + 3];
      }
    } else {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected 7 or 12 numbers, got " +
                               std::to_string(v.size()));
    }
    out.push_back(T);
  }
  return out;
}

std::vector<Scan> readBag(const std::string& path, const std::string& topic,
                          const std::string& world_frame) {
  rosbag::Bag bag(path);  // throws rosbag::BagException with the reason
  tf2::BufferCore tf(ros::Duration(3600.0));
  bool has_tf = false;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}))) {
    const auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    for (const auto& t : msg->transforms) tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
    has_tf = true;
  }
  std::vector<Scan> scans;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topic))) {
    const auto msg = m.instantiate<sensor_msgs::PointCloud2>();
    if (!msg) throw std::runtime_error(topic + " in " + path + " is not sensor_msgs/PointCloud2");
    Scan s;
    s.name = topic + " #" + std::to_string(scans.size());
    try {
      s.cloud = me::tsdfCloudFromMsg(*msg, false);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(s.name + " in " + path + " is malformed: " + e.what());
    }
    if (has_tf) {
      try {
        s.T_W_S = tf2::transformToEigen(
            tf.lookupTransform(world_frame, msg->header.frame_id, msg->header.stamp));
      } catch (const tf2::TransformException& e) {
        std::cerr << "tsdf_integrate: " << s.name << " skipped, no TF " << world_frame << " <- "
                  << msg->header.frame_id << ": " << e.what() << "\n";
        continue;
      }
    }
    scans.push_back(std::move(s));
  }
  if (scans.empty()) throw std::runtime_error("no usable PointCloud2 on " + topic + " in " + path);
  if (!has_tf) std::cout << "no TF in the bag: scans at the origin unless --poses is given\n";
  return scans;
}

SectionClock insertIntoOctomap(const std::vector<Scan>& scans,
                               const std::vector<me::Transform>& poses, double max_range,
                               octomap::OcTree* tree) {
  SectionClock t;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    octomap::Pointcloud cloud;
    for (const me::Vec3f& p : scans[i].cloud.points) {
      if (!p.allFinite()) continue;
      const me::Vec3d q = poses[i] * p.cast<double>();
      cloud.push_back(static_cast<float>(q.x()), static_cast<float>(q.y()),
                      static_cast<float>(q.z()));
    }
    const me::Vec3d o = poses[i].translation();
    t.start();
    tree->insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()), max_range);
    t.stop();
    std::printf("octomap scan %zu: %.2f ms (cpu %.2f ms), %zu nodes\n", i, 1e3 * t.lastWallS(),
                1e3 * t.lastCpuS(), tree->size());
  }
  return t;
}

struct Options {
  std::vector<std::string> scan_files;
  std::string bag, topic, poses_file, out, octomap_out, world_frame = "map", method = "projective";
  double voxel = 0.1, max_range = 20.0, truncation = 0.0;
  int rows = 64, cols = 1024;
  bool compare_octomap = false;
};

std::vector<Scan> loadScans(const Options& o) {
  if (!o.bag.empty()) return readBag(o.bag, o.topic, o.world_frame);
  std::vector<Scan> scans;
  for (const std::string& f : o.scan_files) {
    scans.push_back(Scan{f, readScanFile(f), std::nullopt});
    if (scans.back().cloud.nonfinite > 0) {
      std::printf("%s: %zu non-finite or out-of-bounds points dropped\n", f.c_str(),
                  scans.back().cloud.nonfinite);
    }
  }
  return scans;
}

std::vector<me::Transform> posesOf(const Options& o, const std::vector<Scan>& scans) {
  std::vector<me::Transform> poses;
  if (o.poses_file.empty()) {
    for (const Scan& s : scans) poses.push_back(s.T_W_S.value_or(me::Transform::Identity()));
    return poses;
  }
  poses = readPoses(o.poses_file);
  if (poses.size() != scans.size()) {
    throw std::runtime_error(o.poses_file + " has " + std::to_string(poses.size()) + " poses for " +
                             std::to_string(scans.size()) + " scans");
  }
  return poses;
}

/// Integrates every scan, printing one line each; returns the integration times.
SectionClock integrateAll(const Options& o, const std::vector<Scan>& scans,
                          const std::vector<me::Transform>& poses,
                          const me::TsdfIntegratorConfig& ic, me::Layer* layer) {
  auto integrator = me::makeTsdfIntegrator(ic, layer);
  me::RangeImage::Config rc;
  rc.max_range_m = static_cast<float>(o.max_range);
  rc.clearing_range_m = static_cast<float>(std::min(10.0, o.max_range));
  SectionClock total;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const me::TsdfInputCloud& c = scans[i].cloud;
    total.start();
    const bool organised = c.rows > 1;
    me::RangeImage image(me::RangeImage::fitGeometry(c.points, organised ? c.rows : o.rows,
                                                     organised ? c.cols : o.cols),
                         rc);
    const std::size_t used = image.build(c.points, c.traversability);
    const me::TsdfIntegrationStats st = integrator->integrate(poses[i], image);
    total.stop();
    std::printf(
        "scan %zu (%s): %zu points, %zu used, %.2f ms (cpu %.2f ms), %zu blocks touched (%zu "
        "projected), %zu voxel updates\n",
        i, scans[i].name.c_str(), c.points.size(), used, 1e3 * total.lastWallS(),
        1e3 * total.lastCpuS(), st.blocks_touched, st.blocks_projected, st.voxel_updates);
  }
  const double bytes = static_cast<double>(layer->memoryBytes());
  std::printf(
      "tsdf: %zu scans, %.2f ms total, %.2f ms/scan (cpu %.2f ms/scan); %zu blocks, %zu voxels, "
      "%.0f bytes (%.2f bytes/voxel)\n",
      scans.size(), 1e3 * total.wallS(), 1e3 * total.wallS() / static_cast<double>(scans.size()),
      1e3 * total.cpuS() / static_cast<double>(scans.size()), layer->blockCount(),
      layer->voxelCount(), bytes,
      bytes / static_cast<double>(std::max<std::size_t>(1, layer->voxelCount())));
  return total;
}

/// A bad command line (exit 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Smallest --voxel: a finer grid is 10^6 voxels per cubic metre of surface band, which no
/// scan here needs and which runs for minutes to hours.
constexpr double kMinVoxelM = 0.01;

void checkOptions(const Options& o) {
  if (o.scan_files.empty() == o.bag.empty()) {
    throw UsageError("give either --scans or --bag (see --help)");
  }
  if (!o.bag.empty() && o.topic.empty()) throw UsageError("--bag needs --topic");
  if (!(o.voxel > 0.0)) throw UsageError("--voxel must be > 0");
  if (!(o.voxel >= kMinVoxelM)) {
    std::ostringstream m;
    m << "--voxel " << o.voxel << " m is below the limit of " << kMinVoxelM << " m";
    throw UsageError(m.str());
  }
  if (!(o.max_range > 0.0)) throw UsageError("--max-range must be > 0");
  if (!(o.truncation >= 0.0)) throw UsageError("--truncation must be >= 0");
  if (o.rows <= 0 || o.cols <= 0) throw UsageError("--rows and --cols must be > 0");
}

void run(const Options& o) {
  checkOptions(o);
  const std::vector<Scan> scans = loadScans(o);
  const std::vector<me::Transform> poses = posesOf(o, scans);
  me::Layer layer(me::Layer::Config{o.voxel, 8});
  me::TsdfIntegratorConfig ic;
  ic.method = o.method;
  ic.truncation_distance_m = static_cast<float>(o.truncation > 0.0 ? o.truncation : 3.0 * o.voxel);
  const SectionClock ours = integrateAll(o, scans, poses, ic, &layer);
  if (!o.out.empty()) {
    me::saveLayer(layer, o.out);
    std::printf("wrote %s\n", o.out.c_str());
  }
  if (!o.octomap_out.empty()) {
    const std::size_t occ = me::exportOctomap(layer, ic.state, o.octomap_out);
    std::printf("wrote %s (%zu occupied voxels)\n", o.octomap_out.c_str(), occ);
  }
  if (o.compare_octomap) {
    octomap::OcTree tree(o.voxel);
    const SectionClock octo = insertIntoOctomap(scans, poses, o.max_range, &tree);
    const double n = static_cast<double>(scans.size());
    std::printf("octomap: %.2f ms total, %.2f ms/scan (cpu %.2f ms/scan), %zu nodes\n",
                1e3 * octo.wallS(), 1e3 * octo.wallS() / n, 1e3 * octo.cpuS() / n, tree.size());
    // CPU time: on a shared machine wall time also counts waiting for a core.
    std::printf("ratio: %.2f\n", octo.cpuS() / std::max(1e-9, ours.cpuS()));
    std::printf("wall-clock OctoMap / ours: %.2f\n", octo.wallS() / std::max(1e-9, ours.wallS()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  po::options_description opts(
      "Integrates scans into a traversability TSDF and reports timing and memory.\n"
      "Usage: tsdf_integrate (--scans a.pcd b.bin ... | --bag run.bag --topic /points)\n"
      "                      [--poses poses.txt] [--voxel 0.1] [--out map.tsdf]\n"
      "                      [--octomap map.bt] [--compare-octomap]\n"
      "Exit 0 done, 1 unreadable input or failure, 2 bad command line.\nOptions");
  opts.add_options()("help,h", "print this help")("scans", po::value(&o.scan_files)->multitoken(),
                                                  "PCD, PLY or KITTI .bin scans (sensor frame)")(
      "bag", po::value(&o.bag), "bag with PointCloud2 scans (poses from its /tf, /tf_static)")(
      "topic", po::value(&o.topic), "PointCloud2 topic in --bag")(
      "frame", po::value(&o.world_frame)->default_value(o.world_frame), "world frame for bag TF")(
      "poses", po::value(&o.poses_file), "one pose per scan: 'x y z qx qy qz qw' or KITTI 3x4")(
      "voxel", po::value(&o.voxel)->default_value(o.voxel), "voxel size [m]")(
      "max-range", po::value(&o.max_range)->default_value(o.max_range), "max range [m]")(
      "truncation", po::value(&o.truncation)->default_value(o.truncation),
      "truncation distance [m]; 0: 3 voxels")(
      "method", po::value(&o.method)->default_value(o.method), "projective or ray")(
      "rows", po::value(&o.rows)->default_value(o.rows), "range image rows (unorganised clouds)")(
      "cols", po::value(&o.cols)->default_value(o.cols),
      "range image columns (unorganised clouds)")(
      "out", po::value(&o.out), "write the map (.tsdf)")("octomap", po::value(&o.octomap_out),
                                                         "export occupancy as an OctoMap .bt")(
      "compare-octomap", "also insert the scans into an octomap::OcTree; prints 'ratio: N'");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    o.compare_octomap = vm.count("compare-octomap") > 0;
    run(o);
  } catch (const po::error& e) {
    std::cerr << "tsdf_integrate: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "tsdf_integrate: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tsdf_integrate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
