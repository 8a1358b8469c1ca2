// What a robot measures of each link into it from the pose samples it receives: one-way
// latency from the sender's wall-clock stamp (same host, or synchronized clocks), and loss from
// the sender's sequence numbers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

namespace echelon::links {

class LinkStats {
 public:
  // A sample with sequence number `seq` that arrived `latency_ms` after it was sent (NaN: its
  // stamp cannot be read; it counts as received, with no latency).
  void add(std::uint64_t seq, double latency_ms) {
    if (received_ == 0 || seq < first_) first_ = seq;
    last_ = std::max(last_, seq);
    ++received_;
    if (std::isnan(latency_ms)) return;
    latencies_.push_back(latency_ms);
    if (latencies_.size() > kWindow) latencies_.pop_front();
  }
  std::uint64_t received() const { return received_; }
  std::uint64_t expected() const { return received_ ? last_ - first_ + 1 : 0; }
  double loss() const {
    return expected() ? 1.0 - static_cast<double>(std::min(received_, expected())) / expected()
                      : 0.0;
  }
  // The q-quantile of the latencies of the last kWindow samples (0 when none).
  double latency_ms(double q) const {
    if (latencies_.empty()) return 0.0;
    std::vector<double> v(latencies_.begin(), latencies_.end());
    const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }

 private:
  static constexpr std::size_t kWindow = 2000;
  std::uint64_t first_ = 0, last_ = 0, received_ = 0;
  std::deque<double> latencies_;
};

}  // namespace echelon::links
