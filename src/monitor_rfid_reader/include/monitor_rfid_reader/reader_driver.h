// The R700 driver: configures and starts the inventory preset, consumes the event stream, and hands
// stamped reads to a sink in batches; on any failure (unreachable reader, HTTP error such as 401,
// dropped or stalled stream) it waits with exponential backoff, then stops/configures/starts the
// preset again and resumes the stream. Duplicates re-sent across a reconnection are dropped (the
// duplicate window and the clock mapping persist across connections). Stop() ends the stream
// within about 100 ms, stops the inventory on the reader (stop_on_shutdown) and joins the thread.
//
// Threads: the driver owns one thread; the sink and the logger are called on it, never
// concurrently. status() may be called from any thread.
#ifndef MONITOR_RFID_READER_READER_DRIVER_H_
#define MONITOR_RFID_READER_READER_DRIVER_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "monitor_rfid_reader/event_processor.h"
#include "monitor_rfid_reader/options.h"
#include "monitor_rfid_reader/tag_read.h"

namespace monitor_rfid_reader {

enum class DriverState { kStopped, kConnecting, kStreaming, kBackoff };
const char* ToString(DriverState state);

enum class LogLevel { kInfo, kWarn, kError };

struct DriverStatus {
  DriverState state = DriverState::kStopped;
  StreamCounters counters;  // cumulative over all connections
  ClockEstimate clock;
  std::uint64_t streams_opened = 0;  // successful inventory start + stream connection
  std::uint64_t failures = 0;        // failed attempts and lost streams
  std::uint64_t auth_failures = 0;   // HTTP 401 answers
  std::uint64_t batches = 0;         // sink calls
  std::uint64_t max_batch = 0;       // largest batch handed over (<= max_batch_size)
  double backoff_s = 0.0;            // current wait before the next attempt [s]
  std::string last_error;            // one line
};

class ReaderDriver {
 public:
  using Sink = std::function<void(std::vector<TagRead>&& batch)>;
  using Logger = std::function<void(LogLevel level, const std::string& message)>;
  using HostClock = std::function<double()>;  // host time now [s since the epoch]

  // options must be valid (Validate() == ""). clock defaults to the system (wall) clock.
  ReaderDriver(ReaderOptions options, Sink sink, Logger logger = nullptr,
               HostClock clock = nullptr);
  ~ReaderDriver();
  ReaderDriver(const ReaderDriver&) = delete;
  ReaderDriver& operator=(const ReaderDriver&) = delete;

  void Start();
  void Stop();
  DriverStatus status() const;

 private:
  void Run();
  bool StartInventory(class HttpClient* http, std::string* error);
  void Flush(bool force);
  void Log(LogLevel level, const std::string& message);
  void WaitBackoff(double seconds);
  void PublishStatus(DriverState state);

  ReaderOptions options_;
  Sink sink_;
  Logger logger_;
  HostClock clock_;
  EventProcessor processor_;
  std::vector<TagRead> pending_;
  double pending_since_s_ = 0.0;
  double last_warn_s_ = -1e9;
  std::uint64_t warned_malformed_ = 0, warned_unknown_port_ = 0;

  std::atomic<bool> stop_{false};
  std::mutex wait_mutex_;
  std::condition_variable wait_cv_;
  std::thread thread_;

  mutable std::mutex status_mutex_;
  DriverStatus status_;
};

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_READER_DRIVER_H_
