#pragma once
/*! \file latency_window.hpp
 *  The latencies of the frames published in the last period (wall clock), for the median in
 *  diagnostics. Bounded: at most \p capacity entries are kept.
 */

#include <algorithm>
#include <deque>
#include <utility>
#include <vector>

namespace beacon_landing {

class LatencyWindow {
 public:
  LatencyWindow(double period_s, size_t capacity) : period_s_(period_s), capacity_(capacity) {}

  void add(double now_s, double latency_ms) {
    samples_.emplace_back(now_s, latency_ms);
    if (samples_.size() > capacity_) samples_.pop_front();
  }

  /*! Median of the samples newer than \p now_s - period; false when there are none. */
  bool median(double now_s, double* median_ms, size_t* count) {
    while (!samples_.empty() && samples_.front().first < now_s - period_s_) samples_.pop_front();
    if (samples_.empty()) return false;
    scratch_.clear();
    for (const auto& sample : samples_) scratch_.push_back(sample.second);
    const auto middle = scratch_.begin() + static_cast<long>(scratch_.size() / 2);
    std::nth_element(scratch_.begin(), middle, scratch_.end());
    *median_ms = *middle;
    *count = scratch_.size();
    return true;
  }

 private:
  double period_s_;
  size_t capacity_;
  std::deque<std::pair<double, double>> samples_;
  std::vector<double> scratch_;
};

}  // namespace beacon_landing
