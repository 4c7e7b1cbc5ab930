// Options of the Impinj R700 driver and of the replay source (params/rfid_reader.yaml,
// params/rfid_replay.yaml). Defaults in-class, units in comments; see docs/rfid_reader.md.
#ifndef MONITOR_RFID_READER_OPTIONS_H_
#define MONITOR_RFID_READER_OPTIONS_H_

#include <string>
#include <vector>

#include "monitor_common/options.h"

namespace monitor_rfid_reader {

// Reconnection with exponential backoff after any failure (unreachable reader, HTTP error,
// dropped or stalled stream).
struct ReconnectOptions {
  double initial_backoff_s = 0.5;     // first wait after a failure [s], > 0
  double max_backoff_s = 10.0;        // cap of the wait [s], >= initial_backoff_s
  double backoff_factor = 2.0;        // wait multiplier per consecutive failure, >= 1
  double connect_timeout_s = 3.0;     // TCP/TLS connect timeout [s], > 0
  double request_timeout_s = 5.0;     // whole-request timeout of the REST calls [s], > 0
  double stream_idle_timeout_s = 35;  // no byte for this long = stalled stream [s] (the reader
                                      // sends a keep-alive every 30 s), > 0

  template <class V>
  void Visit(V& v) {
    v("initial_backoff_s", initial_backoff_s);
    v("max_backoff_s", max_backoff_s);
    v("backoff_factor", backoff_factor);
    v("connect_timeout_s", connect_timeout_s);
    v("request_timeout_s", request_timeout_s);
    v("stream_idle_timeout_s", stream_idle_timeout_s);
  }
  std::string Validate() const;
};

// Reader clock -> host clock mapping: a lower envelope of (receive time - reader time) over a
// sliding window, fitted with a line (offset + drift).
struct TimeSyncOptions {
  double window_s = 60.0;          // samples older than this are forgotten [s], > 0
  double bucket_s = 0.5;           // one minimum (receive - reader) kept per bucket [s], > 0
  double min_fit_span_s = 5.0;     // fit a drift only when the buckets span this long [s], >= 0
  double max_drift_ppm = 500.0;    // larger fitted drifts are rejected (offset only) [ppm], > 0
  double reset_threshold_s = 0.5;  // a jump of the offset larger than this resets the filter
                                   // (reader clock stepped) [s], > 0
  double latency_s = 0.0;          // known minimum network latency, subtracted [s], >= 0

  template <class V>
  void Visit(V& v) {
    v("window_s", window_s);
    v("bucket_s", bucket_s);
    v("min_fit_span_s", min_fit_span_s);
    v("max_drift_ppm", max_drift_ppm);
    v("reset_threshold_s", reset_threshold_s);
    v("latency_s", latency_s);
  }
  std::string Validate() const;
};

// Antenna ports and their frames: ports[i] is published with frames[i]. A read from a port not in
// this list is dropped and counted (never published with a guessed frame).
struct AntennaOptions {
  std::vector<double> ports = {1, 2, 3, 4};  // reader antenna ports (integers 1..32, unique)
  std::vector<std::string> frames = {"antenna_1", "antenna_2", "antenna_3", "antenna_4"};
  std::vector<double> transmit_power_dbm = {30.0, 30.0, 30.0, 30.0};  // per port [dBm], 10..33

  template <class V>
  void Visit(V& v) {
    v("ports", ports);
    v("frames", frames);
    v("transmit_power_dbm", transmit_power_dbm);
  }
  std::string Validate() const;
};

// Port -> frame map of the replay source (same rules as AntennaOptions).
struct PortFrameOptions {
  std::vector<double> ports = {1, 2, 3, 4};  // antenna ports (integers 1..32, unique)
  std::vector<std::string> frames = {"antenna_1", "antenna_2", "antenna_3", "antenna_4"};

  template <class V>
  void Visit(V& v) {
    v("ports", ports);
    v("frames", frames);
  }
  std::string Validate() const;
};

// Event parsing and bookkeeping (shared by the driver and the benchmark).
struct ProcessorOptions {
  double gap_threshold_s = 1.0;     // reader-time gap between consecutive reads counted as a gap
                                    // [s], > 0
  int duplicate_window = 4096;      // recent (epc, port, reader time) keys remembered, >= 0
  double min_frequency_hz = 840e6;  // channel frequencies outside [min, max] are malformed [Hz]
  double max_frequency_hz = 960e6;

  template <class V>
  void Visit(V& v) {
    v("gap_threshold_s", gap_threshold_s);
    v("duplicate_window", duplicate_window);
    v("min_frequency_hz", min_frequency_hz);
    v("max_frequency_hz", max_frequency_hz);
  }
  std::string Validate() const;
};

struct ReaderOptions {
  std::string base_url = "https://192.168.1.100";  // reader address (http:// or https://)
  std::string username = "root";                   // HTTP basic auth
  std::string password = "impinj";
  bool verify_tls = false;  // check the reader's certificate (self-signed by default)
  std::string preset_id = "monitor_sarfid";  // preset created (PUT) and started by the driver
  bool configure_preset = true;              // PUT the preset from these options before starting it
                                 // (false: start an existing preset of that id as it is)
  int rf_mode = 4;  // reader RF mode number (see the reader's /api/v1/openapi.json)
  std::string inventory_search_mode =
      "dual-target";                  // single-target | dual-target |
                                      // single-target-with-tagfocus | single-target-b-to-a |
                                      // dual-target-with-b-to-a-select
  int inventory_session = 0;          // Gen2 session, 0..3
  int estimated_tag_population = 16;  // >= 1
  std::vector<std::string> extra_report_fields =
      {};                        // more tagInventory fields to enable
                                 // (the driver always enables epcHex, antennaPort,
                                 // peakRssiCdbm, frequency, phaseAngle, lastSeenTime)
  bool stop_on_shutdown = true;  // POST /profiles/stop when the driver stops
  double batch_period_s = 0.02;  // reads are handed over at least this often [s], >= 0
  int max_batch_size = 500;      // ... or when this many are pending, >= 1
  AntennaOptions antennas;
  ReconnectOptions reconnect;
  TimeSyncOptions time_sync;
  ProcessorOptions processing;

  template <class V>
  void Visit(V& v) {
    v("base_url", base_url);
    v("username", username);
    v("password", password);
    v("verify_tls", verify_tls);
    v("preset_id", preset_id);
    v("configure_preset", configure_preset);
    v("rf_mode", rf_mode);
    v("inventory_search_mode", inventory_search_mode);
    v("inventory_session", inventory_session);
    v("estimated_tag_population", estimated_tag_population);
    v("extra_report_fields", extra_report_fields);
    v("stop_on_shutdown", stop_on_shutdown);
    v("batch_period_s", batch_period_s);
    v("max_batch_size", max_batch_size);
    v("antennas", antennas);
    v("reconnect", reconnect);
    v("time_sync", time_sync);
    v("processing", processing);
  }
  std::string Validate() const;
};

// Replay of a reads CSV (t,epc,antenna,frequency_hz,phase_rad,rssi_dbm).
struct ReplayOptions {
  std::string reads_csv = "";    // path of the reads CSV (required)
  double rate = 1.0;             // playback speed factor, > 0
  bool loop = false;             // start over at the end
  bool use_csv_time = false;     // stamp = CSV t (for sim time); else shifted to start now
  double start_delay_s = 0.5;    // wait before the first read (subscribers connect) [s], >= 0
  double batch_period_s = 0.02;  // reads due within this period go in one message [s], > 0
  PortFrameOptions antennas;     // port -> frame

  template <class V>
  void Visit(V& v) {
    v("reads_csv", reads_csv);
    v("rate", rate);
    v("loop", loop);
    v("use_csv_time", use_csv_time);
    v("start_delay_s", start_delay_s);
    v("batch_period_s", batch_period_s);
    v("antennas", antennas);
  }
  std::string Validate() const;
};

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_OPTIONS_H_
