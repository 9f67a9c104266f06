// replay_eval: the mission evaluation of a recorded bag (no roscore): the same core classes as the
// live mission_evaluator (coverage against the world's ground truth, deployment vs the true
// barrier, handoff bytes, stuck) → report.md, metrics.json, coverage.png, map.png.
#include "marsupial_explorer/ros/mission_evaluator_node.h"
#include "marsupial_explorer/ros/mission_messages.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>
#include <boost/program_options.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace po = boost::program_options;

namespace {

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

me::Transform toTransform(const geometry_msgs::Pose& p) {
  me::Quatd q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  me::Transform T = me::Transform::Identity();
  if (!(q.norm() > 1e-6)) {
    T.matrix().setConstant(me::kNoValue);
    return T;
  }
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = me::Vec3d(p.position.x, p.position.y, p.position.z);
  return T;
}

class Replay {
 public:
  Replay(me::MissionEvaluation* eval, double sample_period_s, double truth_max_age_s)
      : eval_(eval),
        period_(sample_period_s),
        max_age_(truth_max_age_s),
        tf_(ros::Duration(60.0)),
        reader_(eval, topics_, [this](const std::string& frame, const ros::Time& stamp) {
          return inMap(frame, stamp);
        }) {}

  void run(const std::string& bag_path) {
    rosbag::Bag bag;
    bag.open(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    if (view.size() == 0) throw std::runtime_error("bag '" + bag_path + "' holds no messages");
    for (const rosbag::MessageInstance& m : view) {
      const double t = m.getTime().toSec();
      if (std::isnan(next_) || t - next_ > 100.0 * period_) next_ = t;  // the start, or a gap
      // Every sample instant before this message sees all messages up to it.
      while (t > next_) {
        sample(next_);
        next_ += period_;
      }
      handle(m);
      eval_->metrics().observeTime(t);
      ++messages_;
    }
    sample(next_);
    bag.close();
  }

  std::size_t messages() const { return messages_; }
  std::size_t poses() const { return poses_; }

 private:
  void handle(const rosbag::MessageInstance& m) {
    const me::MissionTopics& tp = topics_;
    const std::string& topic = m.getTopic();
    const std::string& type = m.getDataType();
    if (type == "tf2_msgs/TFMessage") {
      const auto tf = m.instantiate<tf2_msgs::TFMessage>();
      for (const auto& ts : tf->transforms) {
        try {
          tf_.setTransform(ts, "bag", topic == "/tf_static");
        } catch (const std::exception&) {
        }
      }
    } else if (type == "geometry_msgs/PoseStamped" &&
               (topic == tp.ground_truth_pose || topic == tp.aerial_truth_pose)) {
      auto& truth = truth_[topic == tp.ground_truth_pose ? 0 : 1];
      truth = *m.instantiate<geometry_msgs::PoseStamped>();
      // The mission starts with the first true pose, as live.
      if (!truth->header.stamp.isZero()) eval_->metrics().observeTime(truth->header.stamp.toSec());
    } else if (type == "diagnostic_msgs/DiagnosticArray" && topic == tp.evaluator_diagnostics) {
      eval_->onDiagnostics(*m.instantiate<diagnostic_msgs::DiagnosticArray>());  // node CPU
    } else {
      reader_.read(topic, m, m.getTime().toSec());
    }
  }

  std::optional<me::Transform> inMap(const std::string& frame, const ros::Time& stamp) {
    const std::string& map = eval_->config().map_frame;
    if (frame.empty() || frame == map) return me::Transform::Identity();
    for (const ros::Time& t : {stamp, ros::Time(0)}) {
      try {
        return tf2::transformToEigen(tf_.lookupTransform(map, frame, t));
      } catch (const std::exception&) {
      }
    }
    return std::nullopt;
  }

  void sample(double t) {
    if (std::isnan(t)) return;
    static const char* base[] = {"ground/base_link", "aerial/base_link"};
    for (int r = 0; r < me::kNumEvalRobots; ++r) {
      std::optional<me::Transform> T;
      if (truth_[r] && std::abs(truth_[r]->header.stamp.toSec() - t) <= max_age_) {
        T = toTransform(truth_[r]->pose);
      } else {
        try {
          const auto ts = tf_.lookupTransform(eval_->config().map_frame, base[r], ros::Time(0));
          if (std::abs(ts.header.stamp.toSec() - t) <= max_age_) T = tf2::transformToEigen(ts);
        } catch (const std::exception&) {
        }
      }
      if (!T) continue;
      eval_->onPose(static_cast<me::EvalRobot>(r), t, *T);
      ++poses_;
    }
  }

  me::MissionEvaluation* eval_;
  me::MissionTopics topics_;
  double period_, max_age_;
  tf2::BufferCore tf_;
  me::MissionMessageReader reader_;  // after topics_ and tf_, which it uses
  std::optional<geometry_msgs::PoseStamped> truth_[me::kNumEvalRobots];
  double next_ = me::kNoValue;
  std::size_t messages_ = 0, poses_ = 0;
};

std::string fmt(double v, int d = 2) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", d, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts(
      "replay_eval --bag <run.bag> --world <name|file.yaml> --out <report_dir> [options]\n"
      "Evaluates a recorded mission against the world's ground truth (no roscore): explored\n"
      "volume per robot, deployment vs the true barrier, handoff bytes, stuck; writes report.md,\n"
      "metrics.json, coverage.png and map.png (docs/mission_evaluator.md)");
  std::string bag, world, out;
  me::MissionEvaluation::Config c;
  c.worlds_dir = ME_WORLDS_DIR;
  double truth_max_age_s = 1.0;
  opts.add_options()("help,h", "print this help")("bag", po::value(&bag), "the recorded bag")(
      "world", po::value(&world), "world name (config/worlds/<name>.yaml) or YAML path")(
      "out", po::value(&out), "report directory (created)")(
      "voxel", po::value(&c.grid.voxel_size_m)->default_value(0.25), "coverage voxel edge [m]")(
      "sample-period", po::value(&c.coverage.min_update_period_s)->default_value(1.0),
      "coverage update period per robot, sim time [s]")(
      "ground-range", po::value(&c.coverage.sensor[0].max_range_m)->default_value(20.0),
      "ground sensor range counted as explored [m]")(
      "aerial-range", po::value(&c.coverage.sensor[1].max_range_m)->default_value(20.0),
      "aerial sensor range counted as explored [m]")(
      "map-frame", po::value(&c.map_frame)->default_value("map"), "world frame of the bag");
  try {
    po::variables_map vm;
    try {
      po::store(po::parse_command_line(argc, argv, opts), vm);
      po::notify(vm);
    } catch (const po::error& e) {
      throw Usage(e.what());
    }
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    if (bag.empty() || world.empty() || out.empty())
      throw Usage("--bag, --world and --out are required");
    if (!std::filesystem::is_regular_file(bag)) throw Usage("--bag '" + bag + "' is not a file");
    if (!(c.coverage.min_update_period_s > 0.0)) throw Usage("--sample-period must be > 0");
    c.world = world;
    me::MissionEvaluation eval(c);
    Replay replay(&eval, c.coverage.min_update_period_s, truth_max_age_s);
    try {
      replay.run(bag);
    } catch (const rosbag::BagException& e) {
      throw std::runtime_error("cannot read bag '" + bag + "': " + e.what());
    }
    if (replay.poses() == 0) {
      throw std::runtime_error("bag '" + bag +
                               "' holds no robot pose (/ground_truth/pose, "
                               "/ground_truth/aerial_pose or TF map -> */base_link)");
    }
    if (!eval.metrics().summarize(eval.coverage()).node_cpu.size()) {
      eval.metrics().note(
          "per-node CPU time is not in this bag (only the live evaluator measures it)");
    }
    const auto files = eval.writeReport(out);
    const me::MissionSummary s = eval.summary();
    std::cout << "replay_eval: " << replay.messages() << " messages, " << fmt(s.duration_s, 1)
              << " s of mission; report in " << out << "\n"
              << "  coverage: ground " << fmt(s.ground_m3, 1) << " m^3, aerial "
              << fmt(s.aerial_m3, 1) << " m^3, both " << fmt(s.combined_m3, 1) << " m^3 of "
              << fmt(s.free_m3, 1) << " m^3 free; beyond the barrier "
              << fmt(100.0 * s.beyond_barrier_fraction, 1) << " % of " << fmt(s.beyond_m3, 1)
              << " m^3\n"
              << "  deployment: "
              << (s.deployed ? "at " + fmt(s.deployment_time_s, 1) + " s, " +
                                   fmt(s.distance_to_barrier_m) + " m from the barrier"
                             : std::string("none"))
              << "; handoff payload/map " << fmt(100.0 * s.payload_to_map_ratio, 3)
              << " %; ground stuck " << (s.ground_stuck ? "yes" : "no") << ", falls "
              << s.fall_events.size() << "\n";
    return 0;
  } catch (const Usage& e) {
    std::cerr << "replay_eval: error: " << e.what() << "\n(see replay_eval --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "replay_eval: error: " << e.what() << "\n";
    return 1;
  }
}
