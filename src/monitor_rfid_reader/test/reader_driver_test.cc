// The driver against the loopback reader emulator: configuration, streaming, malformed lines,
// a dropped connection mid-line, reconnection with resume, duplicates across the reconnection,
// wrong credentials, an unreachable reader, the time mapping and the clean stop.
#include "monitor_rfid_reader/reader_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "monitor_rfid_reader/reader_emulator.h"

namespace monitor_rfid_reader {
namespace {

using Kind = EmulatorAction::Kind;
constexpr double kPi = 3.14159265358979323846;

double WallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct Collector {
  std::mutex mutex;
  std::vector<TagRead> reads;
  std::vector<std::string> logs;
  void Add(std::vector<TagRead>&& batch) {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& r : batch) reads.push_back(std::move(r));
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return reads.size();
  }
};

template <class Pred>
bool WaitFor(Pred pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

ReaderOptions TestOptions(const std::string& base_url) {
  ReaderOptions o;
  o.base_url = base_url;
  o.reconnect.initial_backoff_s = 0.05;
  o.reconnect.max_backoff_s = 0.2;
  o.reconnect.connect_timeout_s = 1.0;
  o.reconnect.request_timeout_s = 1.0;
  return o;
}

struct Event {
  std::string epc;
  int port;
  int rssi_cdbm;
  int freq_khz;
  double phase_deg;
  std::int64_t seen_us;
};

std::vector<Event> MakeEvents(int n, std::int64_t t0_us, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const int channels[] = {865700, 866300, 866900, 867500};
  std::vector<Event> events;
  for (int i = 0; i < n; ++i) {
    char epc[32];
    std::snprintf(epc, sizeof(epc), "E28011%018X", static_cast<unsigned>(rng() % 40));
    events.push_back({epc, 1 + static_cast<int>(rng() % 4), -4000 - static_cast<int>(rng() % 3000),
                      channels[rng() % 4], (rng() % 4096) * 360.0 / 4096.0, t0_us + i * 500});
  }
  return events;
}

std::string Line(const Event& e) {
  return MakeTagEventLine(e.epc, e.port, e.rssi_cdbm, e.freq_khz, e.phase_deg, e.seen_us,
                          e.seen_us + 1000);
}

TEST(ReaderDriverTest, StreamsConfiguresReconnectsAndResumes) {
  ReaderEmulator emulator;
  std::string error;
  ASSERT_TRUE(emulator.Start(&error)) << error;
  const std::vector<Event> events = MakeEvents(600, 1700000000000000LL, 7);
  // Connection 0: events 0..349 in odd-sized chunks with malformed lines mixed in, then half of
  // event 350's line and a dropped connection. Connection 1: the reader re-sends 300..349
  // (duplicates), then 350..599, then holds.
  std::string first;
  for (int i = 0; i < 350; ++i) {
    first += Line(events[i]);
    if (i % 50 == 10)
      first += "{\"eventType\":\"tagInventory\",\"tagInventoryEvent\":{\"epcHex\":\"12\"}}\n";
    if (i % 70 == 3) first += "not json at all\n";
  }
  first += Line(events[350]).substr(0, 40);
  std::string second;
  for (int i = 300; i < 600; ++i) second += Line(events[i]);
  std::mt19937 rng(3);
  emulator.SetGenerator([&, rng](int connection, int step) mutable -> EmulatorAction {
    const std::string& body = connection == 0 ? first : second;
    static thread_local size_t offset;
    if (step == 0) offset = 0;
    if (offset < body.size() && connection <= 1) {
      const size_t n = std::min(body.size() - offset, static_cast<size_t>(1 + rng() % 3000));
      EmulatorAction a{Kind::kSend, body.substr(offset, n)};
      offset += n;
      return a;
    }
    return {connection == 0 ? Kind::kDrop : Kind::kHold, ""};
  });

  Collector collector;
  ReaderOptions options = TestOptions(emulator.base_url());
  options.antennas.transmit_power_dbm = {30.0, 25.5, 30.0, 20.0};
  ReaderDriver driver(
      options, [&](std::vector<TagRead>&& b) { collector.Add(std::move(b)); },
      [&](LogLevel, const std::string& m) {
        std::lock_guard<std::mutex> lock(collector.mutex);
        collector.logs.push_back(m);
      });
  driver.Start();
  ASSERT_TRUE(WaitFor([&] { return collector.size() >= 600; }, 15.0)) << collector.size();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  driver.Stop();

  // Every well-formed event exactly once, with the right fields and units.
  ASSERT_EQ(collector.reads.size(), 600u);
  std::map<std::pair<std::string, std::uint64_t>, const TagRead*> by_key;
  for (const auto& r : collector.reads) {
    EXPECT_TRUE(
        by_key
            .emplace(std::make_pair(r.epc + "/" + std::to_string(r.antenna_port), r.reader_time_us),
                     &r)
            .second);
  }
  for (const Event& e : events) {
    const auto it =
        by_key.find({e.epc + "/" + std::to_string(e.port), static_cast<std::uint64_t>(e.seen_us)});
    ASSERT_NE(it, by_key.end()) << e.epc;
    const TagRead& r = *it->second;
    EXPECT_EQ(r.frame_id, "antenna_" + std::to_string(e.port));
    EXPECT_DOUBLE_EQ(r.rssi_dbm, e.rssi_cdbm / 100.0);
    EXPECT_DOUBLE_EQ(r.frequency_hz, e.freq_khz * 1000.0);
    EXPECT_NEAR(r.phase_rad, e.phase_deg * kPi / 180.0, 1e-4);  // 2 decimals on the wire
    EXPECT_GE(r.phase_rad, 0.0);
    EXPECT_LT(r.phase_rad, 2 * kPi);
  }
  const DriverStatus s = driver.status();
  EXPECT_EQ(s.state, DriverState::kStopped);
  EXPECT_EQ(s.counters.malformed, 7u + 5u);
  EXPECT_EQ(s.counters.duplicates, 50u);
  EXPECT_EQ(s.counters.truncated, 1u);
  EXPECT_EQ(s.streams_opened, 2u);
  EXPECT_GE(s.failures, 1u);
  EXPECT_LE(s.max_batch, static_cast<std::uint64_t>(options.max_batch_size));
  // The preset was configured and started on each connection, and stopped at the end.
  EXPECT_EQ(emulator.puts(), 2);
  EXPECT_EQ(emulator.starts(), 2);
  EXPECT_FALSE(emulator.inventory_running());
  const nlohmann::json preset = nlohmann::json::parse(emulator.preset_body());
  EXPECT_EQ(preset["eventConfig"]["tagInventory"]["phaseAngle"], "enabled");
  EXPECT_EQ(preset["eventConfig"]["tagInventory"]["frequency"], "enabled");
  EXPECT_EQ(preset["eventConfig"]["tagInventory"]["lastSeenTime"], "enabled");
  ASSERT_EQ(preset["antennaConfigs"].size(), 4u);
  EXPECT_EQ(preset["antennaConfigs"][1]["antennaPort"], 2);
  EXPECT_EQ(preset["antennaConfigs"][1]["transmitPowerCdbm"], 2550);
  EXPECT_EQ(preset["antennaConfigs"][3]["inventorySearchMode"], "dual-target");
  EXPECT_EQ(preset["antennaConfigs"][3]["rfMode"], 4);
  emulator.Stop();
}

TEST(ReaderDriverTest, WrongCredentialsAreAOneLineErrorAndNoRead) {
  ReaderEmulator::Options eo;
  eo.password = "secret";
  ReaderEmulator emulator(eo);
  std::string error;
  ASSERT_TRUE(emulator.Start(&error)) << error;
  Collector collector;
  ReaderDriver driver(TestOptions(emulator.base_url()),
                      [&](std::vector<TagRead>&& b) { collector.Add(std::move(b)); });
  driver.Start();
  ASSERT_TRUE(WaitFor([&] { return driver.status().auth_failures >= 2; }, 5.0));
  driver.Stop();
  const DriverStatus s = driver.status();
  EXPECT_NE(s.last_error.find("401 Unauthorized"), std::string::npos) << s.last_error;
  EXPECT_EQ(s.last_error.find('\n'), std::string::npos);
  EXPECT_EQ(collector.size(), 0u);
  EXPECT_EQ(emulator.starts(), 0);
  EXPECT_GE(emulator.unauthorized(), 2);
}

TEST(ReaderDriverTest, UnreachableReaderBacksOffAndStopsPromptly) {
  // A port nobody listens on (bound, then closed).
  int port;
  {
    ReaderEmulator probe;
    std::string error;
    ASSERT_TRUE(probe.Start(&error)) << error;
    port = probe.port();
  }
  ReaderOptions o = TestOptions("http://127.0.0.1:" + std::to_string(port));
  ReaderDriver driver(o, [](std::vector<TagRead>&&) {});
  driver.Start();
  ASSERT_TRUE(WaitFor([&] { return driver.status().failures >= 3; }, 5.0));
  const DriverStatus s = driver.status();
  EXPECT_NE(s.last_error.find("127.0.0.1:" + std::to_string(port)), std::string::npos)
      << s.last_error;
  EXPECT_GT(s.backoff_s, o.reconnect.initial_backoff_s);  // backoff grew
  driver.Stop();
  EXPECT_EQ(driver.status().state, DriverState::kStopped);
}

// Reads paced in real time; the reader clock is 2.5 s behind the host and runs 150 ppm fast; each
// event leaves the reader 0..3 ms after its read (reporting delay). Stamps must come back within
// a few ms of the true read times.
TEST(ReaderDriverTest, MapsReaderTimeToHostTime) {
  ReaderEmulator emulator;
  std::string error;
  ASSERT_TRUE(emulator.Start(&error)) << error;
  const double host0 = WallNow() + 0.1;
  const double offset_s = 2.5, drift = 150e-6;
  const auto reader_us = [&](double host_s) {
    return static_cast<std::int64_t>(
        std::llround((host0 - offset_s + (host_s - host0) * (1.0 + drift)) * 1e6));
  };
  const auto true_host = [&](std::uint64_t us) {
    return host0 + (static_cast<double>(us) * 1e-6 - (host0 - offset_s)) / (1.0 + drift);
  };
  const int n = 600;
  emulator.SetGenerator([&](int connection, int step) -> EmulatorAction {
    if (connection > 0 || step >= n) return {Kind::kHold, ""};
    const double t_read = host0 + step * 0.001;  // 1,000 reads/s for 0.6 s
    const double t_send = t_read + 0.001 * (step % 4);
    const double wait = t_send - WallNow();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    return {Kind::kSend,
            MakeTagEventLine("AB" + std::to_string(10 + step % 50), 1 + step % 4, -5000, 865700,
                             10.0, reader_us(t_read), reader_us(t_send))};
  });
  Collector collector;
  ReaderDriver driver(TestOptions(emulator.base_url()),
                      [&](std::vector<TagRead>&& b) { collector.Add(std::move(b)); });
  driver.Start();
  ASSERT_TRUE(WaitFor([&] { return collector.size() >= static_cast<size_t>(n); }, 10.0));
  driver.Stop();
  std::vector<double> errors;
  for (size_t i = 100; i < collector.reads.size(); ++i) {  // after the first 0.1 s
    const TagRead& r = collector.reads[i];
    errors.push_back(std::abs(r.stamp_s - true_host(r.reader_time_us)));
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.003) << "median stamp error";
  EXPECT_LT(errors[errors.size() * 95 / 100], 0.010) << "95th percentile stamp error";
  const DriverStatus s = driver.status();
  EXPECT_NEAR(s.clock.offset_s, offset_s, 0.01);
  EXPECT_EQ(s.counters.malformed, 0u);
  emulator.Stop();
}

}  // namespace
}  // namespace monitor_rfid_reader
