// Reader clock -> host clock. Each event gives a pair (reader time x, host receive time h); the
// difference y = h - x is the clock offset plus a non-negative transport delay (network,
// buffering, scheduling). The estimator keeps the minimum y per bucket of host time over a sliding
// window (the lower envelope: jitter only ever adds delay) and fits the line y = a + b x under all
// the bucket minima that maximizes it at their mean x (the linear program of Moon, Skelly and
// Towsley, "Estimation and removal of clock skew from network delay measurements", 1999), whose
// optimum is the edge of their lower convex hull spanning the mean. b is the drift. With too short
// a span (or an implausible drift) the offset is the lowest minimum and the drift is zero.
// Not thread-safe: one owner.
#ifndef MONITOR_RFID_READER_TIME_SYNC_H_
#define MONITOR_RFID_READER_TIME_SYNC_H_

#include <cstdint>
#include <deque>

#include "monitor_rfid_reader/options.h"

namespace monitor_rfid_reader {

struct ClockEstimate {
  bool valid = false;
  double offset_s = 0.0;    // host - reader at the newest sample [s]
  double drift_ppm = 0.0;   // d(host - reader)/d(reader) [ppm]
  double residual_s = 0.0;  // RMS of the bucket minima above the fitted line [s]
  int buckets = 0;          // bucket minima in the window
  int resets = 0;           // filter resets after a clock step
};

class ClockMapper {
 public:
  explicit ClockMapper(const TimeSyncOptions& options);

  // Adds one observation: the reader timestamp of an event and its host receive time.
  void AddSample(std::int64_t reader_us, double host_s);
  // Host time of a reader timestamp (requires at least one sample; else reader time itself).
  double ToHost(std::int64_t reader_us) const;
  const ClockEstimate& estimate() const { return estimate_; }
  void Reset();

 private:
  struct Bucket {
    std::int64_t index;  // floor(host time / bucket_s)
    double x;            // reader time - reference [s]
    double y;            // host - reader - reference offset [s]
  };
  void Refit();
  double LineAt(double x) const { return a_ + b_ * x; }

  TimeSyncOptions options_;
  bool have_reference_ = false;
  std::int64_t ref_reader_us_ = 0;
  double ref_host_s_ = 0.0;
  std::deque<Bucket> buckets_;
  double a_ = 0.0, b_ = 0.0;
  int high_buckets_in_a_row_ = 0;
  ClockEstimate estimate_;
};

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_TIME_SYNC_H_
