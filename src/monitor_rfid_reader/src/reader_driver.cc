#include "monitor_rfid_reader/reader_driver.h"

#include <algorithm>
#include <chrono>
#include <iterator>

#include "monitor_rfid_reader/http_client.h"
#include "monitor_rfid_reader/preset.h"

namespace monitor_rfid_reader {
namespace {

constexpr double kWarnPeriodS = 5.0;

double WallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

const char* ToString(DriverState state) {
  switch (state) {
    case DriverState::kStopped:
      return "stopped";
    case DriverState::kConnecting:
      return "connecting";
    case DriverState::kStreaming:
      return "streaming";
    case DriverState::kBackoff:
      return "waiting to reconnect";
  }
  return "?";
}

ReaderDriver::ReaderDriver(ReaderOptions options, Sink sink, Logger logger, HostClock clock)
    : options_(std::move(options)),
      sink_(std::move(sink)),
      logger_(std::move(logger)),
      clock_(clock ? std::move(clock) : HostClock(WallNow)),
      processor_(options_.antennas, options_.processing, options_.time_sync) {}

ReaderDriver::~ReaderDriver() { Stop(); }

void ReaderDriver::Start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { Run(); });
}

void ReaderDriver::Stop() {
  {
    std::lock_guard<std::mutex> lock(wait_mutex_);
    stop_ = true;
  }
  wait_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

DriverStatus ReaderDriver::status() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return status_;
}

void ReaderDriver::Log(LogLevel level, const std::string& message) {
  if (logger_) logger_(level, message);
}

void ReaderDriver::PublishStatus(DriverState state) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.state = state;
  status_.counters = processor_.counters();
  status_.clock = processor_.clock();
}

void ReaderDriver::WaitBackoff(double seconds) {
  std::unique_lock<std::mutex> lock(wait_mutex_);
  wait_cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return stop_.load(); });
}

void ReaderDriver::Flush(bool force) {
  const double now = clock_();
  const auto& c = processor_.counters();
  if (now - last_warn_s_ >= kWarnPeriodS &&
      (c.malformed != warned_malformed_ || c.unknown_port != warned_unknown_port_)) {
    Log(LogLevel::kWarn,
        std::to_string(c.malformed - warned_malformed_) + " malformed events and " +
            std::to_string(c.unknown_port - warned_unknown_port_) +
            " reads from unconfigured ports dropped (last: " + processor_.last_error() + ")");
    warned_malformed_ = c.malformed;
    warned_unknown_port_ = c.unknown_port;
    last_warn_s_ = now;
  }
  if (pending_.empty()) return;
  if (!force && static_cast<int>(pending_.size()) < options_.max_batch_size &&
      now - pending_since_s_ < options_.batch_period_s) {
    return;
  }
  // One stream chunk may complete more reads than max_batch_size: hand them over in pieces.
  const auto max = static_cast<size_t>(options_.max_batch_size);
  std::uint64_t batches = 0, largest = 0;
  if (pending_.size() <= max) {
    largest = pending_.size();
    std::vector<TagRead> batch;
    batch.swap(pending_);
    sink_(std::move(batch));
    batches = 1;
  } else {
    for (size_t begin = 0; begin < pending_.size(); begin += max) {
      const size_t end = std::min(pending_.size(), begin + max);
      std::vector<TagRead> batch(std::make_move_iterator(pending_.begin() + begin),
                                 std::make_move_iterator(pending_.begin() + end));
      largest = std::max<std::uint64_t>(largest, batch.size());
      sink_(std::move(batch));
      ++batches;
    }
    pending_.clear();
  }
  pending_.reserve(max);
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.batches += batches;
  status_.max_batch = std::max(status_.max_batch, largest);
  status_.counters = processor_.counters();
  status_.clock = processor_.clock();
}

bool ReaderDriver::StartInventory(HttpClient* http, std::string* error) {
  const double t = options_.reconnect.request_timeout_s;
  // Stop whatever runs (a preset cannot be replaced while running); "nothing running" answers are
  // fine, but an unreachable reader or refused credentials end the attempt here.
  HttpResult r = http->Request("POST", kStopPath, "", t);
  if (!r.transport_ok || r.status == 401 || r.status == 403) {
    if (r.status == 401) {
      std::lock_guard<std::mutex> lock(status_mutex_);
      ++status_.auth_failures;
    }
    *error = DescribeFailure(http->base_url(), r);
    return false;
  }
  if (options_.configure_preset) {
    r = http->Request("PUT", PresetPath(options_.preset_id), BuildPresetJson(options_), t);
    if (!r.ok()) {
      *error = DescribeFailure(http->base_url(), r);
      return false;
    }
  }
  r = http->Request("POST", StartPath(options_.preset_id), "", t);
  if (!r.ok()) {
    *error = DescribeFailure(http->base_url(), r);
    return false;
  }
  return true;
}

void ReaderDriver::Run() {
  HttpClient http({options_.base_url, options_.username, options_.password, options_.verify_tls,
                   options_.reconnect.connect_timeout_s});
  const ReconnectOptions& rc = options_.reconnect;
  double backoff = rc.initial_backoff_s;
  bool started_once = false;
  pending_.reserve(static_cast<size_t>(options_.max_batch_size));
  while (!stop_) {
    PublishStatus(DriverState::kConnecting);
    std::string error;
    bool had_data = false;
    if (StartInventory(&http, &error)) {
      started_once = true;
      PublishStatus(DriverState::kStreaming);
      {
        std::lock_guard<std::mutex> lock(status_mutex_);
        ++status_.streams_opened;
      }
      const std::uint64_t lines_before = processor_.counters().lines;
      const HttpResult r = http.Stream(
          kStreamPath, rc.stream_idle_timeout_s,
          [this](std::string_view bytes) {
            const double now = clock_();
            if (pending_.empty()) pending_since_s_ = now;
            processor_.Feed(bytes, now, &pending_);
            Flush(options_.batch_period_s <= 0.0);
          },
          [this] { return stop_.load(); }, [this] { Flush(false); });
      processor_.EndOfStream();
      Flush(true);
      had_data = processor_.counters().lines > lines_before;
      if (stop_) break;
      error = DescribeFailure(http.base_url(), r);
    }
    if (stop_) break;
    if (had_data) backoff = rc.initial_backoff_s;
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      ++status_.failures;
      status_.last_error = error;
      status_.backoff_s = backoff;
    }
    Log(had_data ? LogLevel::kWarn : LogLevel::kError,
        error + " (reconnecting in " + std::to_string(backoff) + " s)");
    PublishStatus(DriverState::kBackoff);
    WaitBackoff(backoff);
    backoff = std::min(backoff * rc.backoff_factor, rc.max_backoff_s);
  }
  Flush(true);
  if (options_.stop_on_shutdown && started_once) {
    const HttpResult r =
        http.Request("POST", kStopPath, "", std::min(2.0, options_.reconnect.request_timeout_s));
    if (!r.ok()) Log(LogLevel::kWarn, "could not stop the inventory: " + r.error);
  }
  PublishStatus(DriverState::kStopped);
}

}  // namespace monitor_rfid_reader
