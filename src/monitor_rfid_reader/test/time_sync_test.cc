#include "monitor_rfid_reader/time_sync.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace monitor_rfid_reader {
namespace {

// A reader clock with an offset and a drift against the host: reader = t0 + (t - offset)(1 + d).
struct SimClock {
  double host_start_s = 1.7e9;
  double offset_s = 3.25;
  double drift_ppm = 80.0;
  std::int64_t ReaderUs(double host_s) const {
    const double r = host_start_s - offset_s + (host_s - host_start_s) * (1.0 + drift_ppm * 1e-6);
    return static_cast<std::int64_t>(std::llround(r * 1e6));
  }
};

// Events are read at host time t, stamped with the reader clock, and arrive after a jittered delay
// (exponential, 4 ms mean, with 5% of them held back 50-200 ms); the mapping must put each read
// back at t within a few ms.
TEST(ClockMapperTest, RecoversOffsetAndDriftUnderJitter) {
  TimeSyncOptions options;
  ClockMapper mapper(options);
  SimClock clock;
  std::mt19937 rng(42);
  std::exponential_distribution<double> delay(1.0 / 0.004);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double min_latency_s = 0.0005;
  double max_err = 0.0, sum_err = 0.0;
  int n_err = 0;
  for (int i = 0; i < 200 * 120; ++i) {  // 200 reads/s for 120 s
    const double t = clock.host_start_s + i * 0.005;
    double d = min_latency_s + delay(rng);
    if (uniform(rng) < 0.05) d += 0.05 + 0.15 * uniform(rng);
    const std::int64_t reader_us = clock.ReaderUs(t);
    mapper.AddSample(reader_us, t + d);
    if (i > 200 * 10) {  // after 10 s of warm-up
      const double err = mapper.ToHost(reader_us) - t;
      max_err = std::max(max_err, std::abs(err));
      sum_err += std::abs(err);
      ++n_err;
    }
  }
  const ClockEstimate& e = mapper.estimate();
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.drift_ppm, -clock.drift_ppm, 5.0);  // host - reader shrinks as the reader runs fast
  EXPECT_LT(max_err, 0.003);
  EXPECT_LT(sum_err / n_err, 0.0015);
  EXPECT_GT(e.buckets, 100);
  EXPECT_EQ(e.resets, 0);
}

TEST(ClockMapperTest, OffsetOnlyBeforeTheFitSpan) {
  TimeSyncOptions options;
  options.min_fit_span_s = 5.0;
  ClockMapper mapper(options);
  mapper.AddSample(1000000, 2.0);  // host - reader = 1 s
  mapper.AddSample(1600000, 2.7);  // 1.1 s (delayed)
  EXPECT_DOUBLE_EQ(mapper.estimate().drift_ppm, 0.0);
  EXPECT_NEAR(mapper.ToHost(1500000), 2.5, 1e-9);
}

TEST(ClockMapperTest, LatencyIsSubtracted) {
  TimeSyncOptions options;
  options.latency_s = 0.002;
  ClockMapper mapper(options);
  mapper.AddSample(1000000, 2.0);
  EXPECT_NEAR(mapper.ToHost(1000000), 1.998, 1e-9);
}

TEST(ClockMapperTest, ResetsWhenTheReaderClockSteps) {
  TimeSyncOptions options;
  ClockMapper mapper(options);
  for (int i = 0; i < 100; ++i) mapper.AddSample(1000000000LL + i * 100000, 5000.0 + i * 0.1);
  EXPECT_NEAR(mapper.ToHost(1000000000LL + 50 * 100000), 5005.0, 1e-6);
  // The reader clock jumps 10 s forward (NTP step): events now look 10 s early.
  for (int i = 100; i < 120; ++i) mapper.AddSample(1010000000LL + i * 100000, 5000.0 + i * 0.1);
  EXPECT_GE(mapper.estimate().resets, 1);
  EXPECT_NEAR(mapper.ToHost(1010000000LL + 110 * 100000), 5011.0, 1e-6);
  // ... and 10 s back: every bucket minimum sits far above the line until the filter resets.
  for (int i = 120; i < 200; ++i) mapper.AddSample(1000000000LL + i * 100000, 5000.0 + i * 0.1);
  EXPECT_GE(mapper.estimate().resets, 2);
  EXPECT_NEAR(mapper.ToHost(1000000000LL + 190 * 100000), 5019.0, 1e-6);
}

}  // namespace
}  // namespace monitor_rfid_reader
