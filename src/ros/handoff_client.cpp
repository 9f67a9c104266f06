#include "marsupial_explorer/ros/handoff_client.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/ros/handoff_log.h"

#include <marsupial_explorer/HandoffLog.h>

#include <algorithm>
#include <chrono>

namespace me {

void HandoffClient::Config::validate() const {
  checkNotEmpty(service, "handoff/service");
  check(initial_backoff_s, GT, 0.0, "handoff/initial_backoff_s");
  check(max_backoff_s, GE, initial_backoff_s, "handoff/max_backoff_s");
  check(max_attempts, GE, 1, "handoff/max_attempts");
}

const char* handoffStateName(HandoffClient::State s) {
  switch (s) {
    case HandoffClient::State::kIdle:
      return "idle";
    case HandoffClient::State::kSending:
      return "sending";
    case HandoffClient::State::kAccepted:
      return "accepted";
    case HandoffClient::State::kRefused:
      return "refused";
    case HandoffClient::State::kGaveUp:
      return "gave up";
  }
  return "?";
}

HandoffClient::HandoffClient(ros::NodeHandle& nh, const Config& config)
    : config_((config.validate(), config)),
      client_(nh.serviceClient<::marsupial_explorer::HandoffGraph>(config.service)),
      log_pub_(nh.advertise<::marsupial_explorer::HandoffLog>("handoff_log", 20)),
      worker_([this] { run(); }) {}

HandoffClient::~HandoffClient() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

bool HandoffClient::submit(const HandoffRequest& request, std::uint64_t map_bytes) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_ || outcome_.state == State::kSending) return false;
    pending_ = request;
    pending_map_bytes_ = map_bytes;
    outcome_ = Outcome{State::kSending, request.id, 0, "", 0};
  }
  wake_.notify_all();
  return true;
}

HandoffClient::Outcome HandoffClient::outcome() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outcome_;
}

void HandoffClient::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) break;
    ::marsupial_explorer::HandoffGraph srv;
    srv.request = toMsg(*pending_);
    srv.request.map_bytes = pending_map_bytes_;
    const HandoffId id = pending_->id;
    pending_.reset();
    double backoff_s = config_.initial_backoff_s;
    for (int attempt = 1; attempt <= config_.max_attempts && !stop_; ++attempt) {
      outcome_.attempts = attempt;
      lock.unlock();
      const bool reached = client_.waitForExistence(ros::Duration(0.5)) && client_.call(srv);
      lock.lock();
      if (reached) {
        outcome_.state = srv.response.accepted ? State::kAccepted : State::kRefused;
        outcome_.message = srv.response.message;
        outcome_.frontiers_accepted = srv.response.frontiers_accepted;
        if (srv.response.accepted) {
          ROS_INFO("handoff %lu accepted after %d attempt(s): %u frontiers", id.value(), attempt,
                   srv.response.frontiers_accepted);
        } else {
          ROS_WARN("handoff %lu refused: %s", id.value(), srv.response.message.c_str());
        }
        publishLog(srv.request, srv.response.accepted ? ::marsupial_explorer::HandoffLog::ACCEPTED
                                                      : ::marsupial_explorer::HandoffLog::REFUSED);
        break;
      }
      if (attempt == config_.max_attempts) {
        outcome_.state = State::kGaveUp;
        outcome_.message = "service '" + client_.getService() + "' unreachable after " +
                           std::to_string(attempt) + " attempts";
        ROS_ERROR("handoff %lu: %s", id.value(), outcome_.message.c_str());
        publishLog(srv.request, ::marsupial_explorer::HandoffLog::GAVE_UP);
        break;
      }
      ROS_WARN_THROTTLE(5.0, "handoff %lu: service '%s' unreachable, retrying in %.1f s",
                        id.value(), client_.getService().c_str(), backoff_s);
      wake_.wait_for(lock, std::chrono::duration<double>(backoff_s), [this] { return stop_; });
      backoff_s = std::min(2.0 * backoff_s, config_.max_backoff_s);
    }
  }
}

// Called with mutex_ held (outcome_ is read); publishing does not block on the network.
void HandoffClient::publishLog(const ::marsupial_explorer::HandoffGraph::Request& req,
                               std::uint8_t outcome) {
  log_pub_.publish(makeHandoffLog(req, outcome, outcome_.message, "ground",
                                  outcome_.frontiers_accepted,
                                  static_cast<std::uint32_t>(outcome_.attempts), req.map_bytes));
}

}  // namespace me
