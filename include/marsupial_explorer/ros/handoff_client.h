// Ground side of the handoff (paper §IV-B): sends one HandoffGraph request at a time to the
// aerial robot from a worker thread, retrying with exponential backoff while the service is
// unreachable, until the request is accepted or refused (or the attempts run out), then publishes
// one marsupial_explorer/HandoffLog record on `handoff_log` (side "ground"). The planner thread
// never blocks on the network. Thread-safe.
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"

#include <marsupial_explorer/HandoffGraph.h>
#include <ros/ros.h>

#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace me {

class HandoffClient {
 public:
  struct Config {
    std::string service = "handoff_graph";  //!< the aerial robot's HandoffGraph service
    double initial_backoff_s = 0.5;         //!< first wait after a failed call [s], > 0
    double max_backoff_s = 8.0;             //!< the wait doubles up to this [s], >= initial
    int max_attempts = 20;                  //!< then the handoff is given up, >= 1
    void validate() const;
  };
  enum class State { kIdle, kSending, kAccepted, kRefused, kGaveUp };
  struct Outcome {
    State state = State::kIdle;
    HandoffId id;
    int attempts = 0;
    std::string message;  //!< the aerial side's reason, or why it was given up
    std::uint32_t frontiers_accepted = 0;
  };

  HandoffClient(ros::NodeHandle& nh, const Config& config);
  ~HandoffClient();
  HandoffClient(const HandoffClient&) = delete;
  HandoffClient& operator=(const HandoffClient&) = delete;

  /// Starts sending `request` unless one is in flight; returns false (and does nothing) then.
  /// `map_bytes`: the ground robot's full TSDF map now (voxel data), sent along and logged.
  bool submit(const HandoffRequest& request, std::uint64_t map_bytes = 0);
  Outcome outcome() const;

 private:
  void run();
  void publishLog(const ::marsupial_explorer::HandoffGraph::Request& req, std::uint8_t outcome);

  Config config_;
  ros::ServiceClient client_;
  ros::Publisher log_pub_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<HandoffRequest> pending_;
  std::uint64_t pending_map_bytes_ = 0;
  Outcome outcome_;
  bool stop_ = false;
  std::thread worker_;
};

const char* handoffStateName(HandoffClient::State s);

}  // namespace me
