#include "monitor_rfid_reader/options.h"

#include <cmath>
#include <set>

namespace monitor_rfid_reader {
namespace {

using monitor_common::Check;

std::string CheckPortsAndFrames(const std::vector<double>& ports,
                                const std::vector<std::string>& frames) {
  Check check;
  check.That(!ports.empty(), "ports", "must list at least one port");
  std::set<int> seen;
  for (double p : ports) {
    const bool integral = std::isfinite(p) && p == std::floor(p) && p >= 1 && p <= 32;
    check.That(integral, "ports", "must be integers in 1..32 (got " + std::to_string(p) + ")");
    if (integral) check.That(seen.insert(static_cast<int>(p)).second, "ports", "must be unique");
  }
  check.Size("frames", frames.size(), ports.size());
  for (const auto& f : frames) check.NotEmpty("frames", f);
  return check.error();
}

}  // namespace

std::string ReconnectOptions::Validate() const {
  return Check()
      .Positive("initial_backoff_s", initial_backoff_s)
      .That(max_backoff_s >= initial_backoff_s, "max_backoff_s", "must be >= initial_backoff_s")
      .InRange("backoff_factor", backoff_factor, 1.0, 100.0)
      .Positive("connect_timeout_s", connect_timeout_s)
      .Positive("request_timeout_s", request_timeout_s)
      .Positive("stream_idle_timeout_s", stream_idle_timeout_s)
      .error();
}

std::string TimeSyncOptions::Validate() const {
  return Check()
      .Positive("window_s", window_s)
      .Positive("bucket_s", bucket_s)
      .That(bucket_s < window_s, "bucket_s", "must be < window_s")
      .NonNegative("min_fit_span_s", min_fit_span_s)
      .Positive("max_drift_ppm", max_drift_ppm)
      .Positive("reset_threshold_s", reset_threshold_s)
      .NonNegative("latency_s", latency_s)
      .error();
}

std::string AntennaOptions::Validate() const {
  Check check;
  const std::string e = CheckPortsAndFrames(ports, frames);
  if (!e.empty()) return e;
  check.Size("transmit_power_dbm", transmit_power_dbm.size(), ports.size());
  for (double p : transmit_power_dbm) check.InRange("transmit_power_dbm", p, 10.0, 33.0);
  return check.error();
}

std::string PortFrameOptions::Validate() const { return CheckPortsAndFrames(ports, frames); }

std::string ProcessorOptions::Validate() const {
  return Check()
      .Positive("gap_threshold_s", gap_threshold_s)
      .InRange("duplicate_window", duplicate_window, 0, 1e7)
      .Positive("min_frequency_hz", min_frequency_hz)
      .That(max_frequency_hz > min_frequency_hz, "max_frequency_hz", "must be > min_frequency_hz")
      .error();
}

std::string ReaderOptions::Validate() const {
  Check check;
  check
      .That(base_url.rfind("http://", 0) == 0 || base_url.rfind("https://", 0) == 0, "base_url",
            "must start with http:// or https:// (got '" + base_url + "')")
      .NotEmpty("preset_id", preset_id)
      .That(preset_id.find_first_of("/?#% ") == std::string::npos, "preset_id",
            "must not contain / ? # % or spaces")
      .InRange("rf_mode", rf_mode, 0, 100000)
      .OneOf("inventory_search_mode", inventory_search_mode,
             {"single-target", "dual-target", "single-target-with-tagfocus", "single-target-b-to-a",
              "dual-target-with-b-to-a-select"})
      .InRange("inventory_session", inventory_session, 0, 3)
      .InRange("estimated_tag_population", estimated_tag_population, 1, 100000)
      .NonNegative("batch_period_s", batch_period_s)
      .InRange("max_batch_size", max_batch_size, 1, 1e6);
  for (const auto& f : extra_report_fields) {
    check.OneOf("extra_report_fields", f,
                {"epc", "xpcHex", "tid", "tidHex", "transmitPowerCdbm", "pc"});
  }
  return check.Nested("antennas", antennas.Validate())
      .Nested("reconnect", reconnect.Validate())
      .Nested("time_sync", time_sync.Validate())
      .Nested("processing", processing.Validate())
      .error();
}

std::string ReplayOptions::Validate() const {
  return Check()
      .NotEmpty("reads_csv", reads_csv)
      .Positive("rate", rate)
      .NonNegative("start_delay_s", start_delay_s)
      .Positive("batch_period_s", batch_period_s)
      .Nested("antennas", antennas.Validate())
      .error();
}

}  // namespace monitor_rfid_reader
