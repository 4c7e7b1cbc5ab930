#include "monitor_rfid_reader/time_sync.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace monitor_rfid_reader {

ClockMapper::ClockMapper(const TimeSyncOptions& options) : options_(options) {}

void ClockMapper::Reset() {
  const int resets = estimate_.resets;
  have_reference_ = false;
  buckets_.clear();
  a_ = b_ = 0.0;
  high_buckets_in_a_row_ = 0;
  estimate_ = ClockEstimate();
  estimate_.resets = resets;
}

void ClockMapper::AddSample(std::int64_t reader_us, double host_s) {
  if (!have_reference_) {
    have_reference_ = true;
    ref_reader_us_ = reader_us;
    ref_host_s_ = host_s;
  }
  double x = static_cast<double>(reader_us - ref_reader_us_) * 1e-6;
  double y = (host_s - ref_host_s_) - x;
  if (estimate_.valid && y < LineAt(x) - options_.reset_threshold_s) {
    // Arrived long before it could have been sent: the reader clock jumped forward.
    Reset();
    ++estimate_.resets;
    AddSample(reader_us, host_s);
    return;
  }
  const auto index = static_cast<std::int64_t>(std::floor(host_s / options_.bucket_s));
  bool changed = false;
  if (buckets_.empty() || buckets_.back().index != index) {
    if (estimate_.valid && !buckets_.empty()) {
      const Bucket& done = buckets_.back();
      high_buckets_in_a_row_ =
          done.y > LineAt(done.x) + options_.reset_threshold_s ? high_buckets_in_a_row_ + 1 : 0;
      if (high_buckets_in_a_row_ >= 3) {
        // Every recent minimum far above the line: the reader clock jumped backward.
        Reset();
        ++estimate_.resets;
        AddSample(reader_us, host_s);
        return;
      }
    }
    buckets_.push_back({index, x, y});
    changed = true;
  } else if (y < buckets_.back().y) {
    buckets_.back().x = x;
    buckets_.back().y = y;
    changed = true;
  }
  const auto window_buckets = static_cast<std::int64_t>(options_.window_s / options_.bucket_s);
  while (!buckets_.empty() && buckets_.front().index <= index - window_buckets) {
    buckets_.pop_front();
    changed = true;
  }
  if (changed) Refit();
  estimate_.offset_s =
      ref_host_s_ - static_cast<double>(ref_reader_us_) * 1e-6 + LineAt(x) - options_.latency_s;
}

void ClockMapper::Refit() {
  std::vector<std::pair<double, double>> p;
  p.reserve(buckets_.size());
  for (const auto& b : buckets_) p.emplace_back(b.x, b.y);
  std::sort(p.begin(), p.end());
  double mean_x = 0.0, min_y = p.front().second;
  for (const auto& q : p) {
    mean_x += q.first;
    min_y = std::min(min_y, q.second);
  }
  mean_x /= static_cast<double>(p.size());
  a_ = min_y;
  b_ = 0.0;
  const double span = p.back().first - p.front().first;
  if (p.size() >= 2 && span > 0.0 && span >= options_.min_fit_span_s) {
    // Lower convex hull (monotone chain), then its edge over the mean x.
    std::vector<std::pair<double, double>> hull;
    for (const auto& q : p) {
      while (hull.size() >= 2) {
        const auto& o = hull[hull.size() - 2];
        const auto& m = hull.back();
        const double cross = (m.first - o.first) * (q.second - o.second) -
                             (m.second - o.second) * (q.first - o.first);
        if (cross > 0.0) break;
        hull.pop_back();
      }
      hull.push_back(q);
    }
    for (size_t i = 0; i + 1 < hull.size(); ++i) {
      if (hull[i + 1].first >= mean_x && hull[i + 1].first > hull[i].first) {
        const double b =
            (hull[i + 1].second - hull[i].second) / (hull[i + 1].first - hull[i].first);
        if (std::abs(b) * 1e6 <= options_.max_drift_ppm) {
          b_ = b;
          a_ = hull[i].second - b * hull[i].first;
        }
        break;
      }
    }
  }
  double sq = 0.0;
  for (const auto& q : p) sq += (q.second - LineAt(q.first)) * (q.second - LineAt(q.first));
  estimate_.valid = true;
  estimate_.drift_ppm = b_ * 1e6;
  estimate_.residual_s = std::sqrt(sq / static_cast<double>(p.size()));
  estimate_.buckets = static_cast<int>(p.size());
}

double ClockMapper::ToHost(std::int64_t reader_us) const {
  if (!have_reference_) return static_cast<double>(reader_us) * 1e-6;
  const double x = static_cast<double>(reader_us - ref_reader_us_) * 1e-6;
  return ref_host_s_ + x + LineAt(x) - options_.latency_s;
}

}  // namespace monitor_rfid_reader
