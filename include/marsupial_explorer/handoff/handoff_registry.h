// Idempotent handling of HandoffGraph requests (paper §IV-B): the first request with an id is
// validated and, if valid, applied once; a repeated id gets the first answer again and is never
// applied twice (the ground side retries until it hears back). Thread-safe.
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/handoff/handoff_validation.h"

#include <deque>
#include <functional>
#include <mutex>
#include <unordered_map>

namespace me {

class HandoffRegistry {
 public:
  /// `apply` receives each accepted request exactly once; it returns how many frontiers it took.
  using Apply = std::function<std::uint32_t(const HandoffRequest&)>;

  HandoffRegistry(const HandoffLimits& limits, Apply apply, std::size_t remembered_ids = 1024);

  HandoffResponse handle(const HandoffRequest& request);
  std::size_t appliedCount() const;
  std::size_t repeatedCount() const;

 private:
  HandoffLimits limits_;
  Apply apply_;
  std::size_t remembered_ids_;
  mutable std::mutex mutex_;
  std::unordered_map<HandoffId, HandoffResponse> answers_;
  std::deque<HandoffId> order_;  //!< oldest first, for forgetting beyond remembered_ids_
  std::size_t applied_ = 0;
  std::size_t repeated_ = 0;
};

}  // namespace me
