#include "marsupial_explorer/common/scoped_timer.h"

#include <algorithm>

namespace me {

void TimingStats::add(double seconds) {
  ++count_;
  total_s_ += seconds;
  min_s_ = std::min(min_s_, seconds);
  max_s_ = std::max(max_s_, seconds);
  last_s_ = seconds;
}

}  // namespace me
