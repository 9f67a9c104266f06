// Wall-clock timing of code sections: TimingStats accumulates, ScopedTimer adds one sample.
// Not thread-safe: use one TimingStats per thread or guard it.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>

namespace me {

/// Running count / total / min / max of durations [s].
class TimingStats {
 public:
  void add(double seconds);
  void reset() { *this = TimingStats(); }
  std::uint64_t count() const { return count_; }
  double totalS() const { return total_s_; }
  double meanS() const { return count_ ? total_s_ / static_cast<double>(count_) : 0.0; }
  double minS() const { return count_ ? min_s_ : 0.0; }
  double maxS() const { return count_ ? max_s_ : 0.0; }
  double lastS() const { return last_s_; }

 private:
  std::uint64_t count_ = 0;
  double total_s_ = 0.0;
  double min_s_ = std::numeric_limits<double>::infinity();
  double max_s_ = 0.0;
  double last_s_ = 0.0;
};

/// Measures the time from construction to destruction (or stop()) into a TimingStats.
class ScopedTimer {
 public:
  explicit ScopedTimer(TimingStats* stats)
      : stats_(stats), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { stop(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

  /// Seconds since construction, without stopping.
  double elapsedS() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  /// Records the sample once; later calls and the destructor do nothing. Returns seconds.
  double stop() {
    if (stats_ == nullptr) return 0.0;
    const double s = elapsedS();
    stats_->add(s);
    stats_ = nullptr;
    return s;
  }

 private:
  TimingStats* stats_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace me
