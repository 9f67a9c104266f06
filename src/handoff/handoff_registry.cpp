#include "marsupial_explorer/handoff/handoff_registry.h"

#include "marsupial_explorer/common/config_check.h"

namespace me {

HandoffRegistry::HandoffRegistry(const HandoffLimits& limits, Apply apply,
                                 std::size_t remembered_ids)
    : limits_(limits), apply_(std::move(apply)), remembered_ids_(remembered_ids) {
  limits_.validate();
  check(remembered_ids_, GT, std::size_t{0}, "remembered_ids");
  if (!apply_) throw ConfigError("apply", "must be a callable");
}

HandoffResponse HandoffRegistry::handle(const HandoffRequest& request) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto seen = answers_.find(request.id);
  if (seen != answers_.end()) {
    ++repeated_;
    return seen->second;
  }
  HandoffResponse response;
  const ValidationResult v = validateHandoff(request, limits_);
  if (!v.ok) {
    response.accepted = false;
    response.message = "refused: " + v.reason;
  } else {
    response.frontiers_accepted = apply_(request);
    response.accepted = true;
    response.message = "accepted handoff " + std::to_string(request.id.value()) + " with " +
                       std::to_string(request.graph.nodes.size()) + " nodes";
    ++applied_;
  }
  answers_.emplace(request.id, response);
  order_.push_back(request.id);
  while (order_.size() > remembered_ids_) {
    answers_.erase(order_.front());
    order_.pop_front();
  }
  return response;
}

std::size_t HandoffRegistry::appliedCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return applied_;
}

std::size_t HandoffRegistry::repeatedCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return repeated_;
}

}  // namespace me
