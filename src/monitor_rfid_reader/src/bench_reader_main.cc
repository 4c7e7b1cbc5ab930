// bench_reader: throughput of the R700 driver core (scripts/bench_reader.sh).
//   bench_reader [--parse N] [--e2e N] [--paced_s S] [--rate R]
// 1. parse: N synthetic NDJSON tag events through EventProcessor (line split, JSON parse, unit
//    conversion, duplicate check, clock mapping) from memory; also nlohmann::json::parse alone on
//    the same lines, for scale.
// 2. e2e: N events streamed as fast as possible by the loopback emulator through libcurl and the
//    ReaderDriver to a sink.
// 3. paced: R reads/s for S s through the same path; delivered count, largest batch and the
//    send-to-sink latency percentiles show whether a queue builds up.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "monitor_rfid_reader/event_processor.h"
#include "monitor_rfid_reader/reader_driver.h"
#include "monitor_rfid_reader/reader_emulator.h"

namespace {

using monitor_rfid_reader::EmulatorAction;
using monitor_rfid_reader::MakeTagEventLine;
using Clock = std::chrono::steady_clock;

double WallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string EventLine(long long k, std::int64_t reader_us) {
  char epc[32];
  std::snprintf(epc, sizeof(epc), "E2801170%016llX", static_cast<unsigned long long>(k % 100));
  const int channels[] = {865700, 866300, 866900, 867500};
  return MakeTagEventLine(epc, 1 + static_cast<int>(k % 4), -5000 - static_cast<int>(k % 13) * 50,
                          channels[(k / 4) % 4], std::fmod(static_cast<double>(k) * 7.31, 360.0),
                          reader_us, reader_us + 500);
}

void BenchParse(long long n) {
  std::string buffer;
  const std::int64_t t0 = 1700000000000000LL;
  for (long long k = 0; k < n; ++k) buffer += EventLine(k, t0 + k * 500);
  monitor_rfid_reader::ReaderOptions o;
  monitor_rfid_reader::EventProcessor p(o.antennas, o.processing, o.time_sync);
  std::vector<monitor_rfid_reader::TagRead> out;
  out.reserve(1024);
  size_t reads = 0;
  const auto start = Clock::now();
  const size_t chunk = 16 * 1024;
  for (size_t off = 0; off < buffer.size(); off += chunk) {
    const double host = 1700000005.0 + static_cast<double>(off) / buffer.size() * (n * 0.0005);
    p.Feed(std::string_view(buffer).substr(off, chunk), host, &out);
    reads += out.size();
    out.clear();
  }
  const double s = std::chrono::duration<double>(Clock::now() - start).count();
  size_t json_ok = 0;
  const auto js = Clock::now();
  size_t begin = 0;
  while (begin < buffer.size()) {
    const size_t end = buffer.find('\n', begin);
    json_ok += !nlohmann::json::parse(buffer.begin() + begin, buffer.begin() + end, nullptr, false)
                    .is_discarded();
    begin = end + 1;
  }
  const double jsec = std::chrono::duration<double>(Clock::now() - js).count();
  std::printf(
      "parse: %zu reads of %lld events in %.3f s = %.0f reads/s (%.2f us/read); "
      "nlohmann::json::parse alone: %.0f lines/s (%.2f us/line, %zu ok); malformed %llu\n",
      reads, n, s, reads / s, 1e6 * s / reads, json_ok / jsec, 1e6 * jsec / json_ok, json_ok,
      static_cast<unsigned long long>(p.counters().malformed));
}

struct Sink {
  std::mutex mutex;
  size_t reads = 0;
  double first_s = 0, last_s = 0;
  std::vector<double> latencies;  // sink time - send time (the read's stamp ~ send time) [s]
};

bool RunDriver(monitor_rfid_reader::ReaderEmulator* emulator, Sink* sink, size_t expect,
               double timeout_s, monitor_rfid_reader::DriverStatus* status) {
  monitor_rfid_reader::ReaderOptions o;
  o.base_url = emulator->base_url();
  o.reconnect.initial_backoff_s = 0.05;
  monitor_rfid_reader::ReaderDriver driver(
      o, [sink](std::vector<monitor_rfid_reader::TagRead>&& batch) {
        const double now = WallNow();
        std::lock_guard<std::mutex> lock(sink->mutex);
        if (sink->reads == 0) sink->first_s = now;
        sink->last_s = now;
        sink->reads += batch.size();
        for (const auto& r : batch) sink->latencies.push_back(now - r.stamp_s);
      });
  driver.Start();
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    {
      std::lock_guard<std::mutex> lock(sink->mutex);
      if (sink->reads >= expect) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  driver.Stop();
  *status = driver.status();
  return sink->reads >= expect;
}

void BenchEndToEnd(long long n) {
  monitor_rfid_reader::ReaderEmulator emulator;
  std::string error;
  if (!emulator.Start(&error)) {
    std::cerr << "bench_reader: " << error << "\n";
    std::exit(1);
  }
  const long long per_chunk = 200;
  emulator.SetGenerator([&](int connection, int step) -> EmulatorAction {
    if (connection > 0 || step * per_chunk >= n) return {EmulatorAction::Kind::kHold, ""};
    std::string data;
    const auto now_us = static_cast<std::int64_t>(WallNow() * 1e6);
    for (long long k = step * per_chunk; k < std::min(n, (step + 1) * per_chunk); ++k) {
      data += EventLine(k, now_us + k % per_chunk);  // distinct (epc, port, time) keys
    }
    return {EmulatorAction::Kind::kSend, data};
  });
  Sink sink;
  monitor_rfid_reader::DriverStatus st;
  const double t0 = WallNow();
  const bool ok = RunDriver(&emulator, &sink, static_cast<size_t>(n), 120.0, &st);
  const double s = sink.last_s - t0;
  std::printf(
      "e2e: %zu of %lld reads over HTTP loopback in %.3f s = %.0f reads/s (from driver start, "
      "incl. preset setup); largest batch %llu, batches %llu, duplicates %llu%s\n",
      sink.reads, n, s, sink.reads / s, static_cast<unsigned long long>(st.max_batch),
      static_cast<unsigned long long>(st.batches),
      static_cast<unsigned long long>(st.counters.duplicates), ok ? "" : " (INCOMPLETE)");
}

void BenchPaced(double seconds, double rate) {
  monitor_rfid_reader::ReaderEmulator emulator;
  std::string error;
  if (!emulator.Start(&error)) {
    std::cerr << "bench_reader: " << error << "\n";
    std::exit(1);
  }
  const long long n = static_cast<long long>(seconds * rate);
  const double period = 0.005;  // the emulator sends every 5 ms what is due
  double t_start = 0;
  long long sent = 0;
  emulator.SetGenerator([&](int connection, int step) -> EmulatorAction {
    if (step == 0) t_start = WallNow();
    if (connection > 0 || sent >= n) return {EmulatorAction::Kind::kHold, ""};
    const double due = t_start + step * period;
    const double wait = due - WallNow();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    const long long until = std::min(n, static_cast<long long>((step + 1) * period * rate));
    std::string data;
    const auto now_us = static_cast<std::int64_t>(WallNow() * 1e6);
    for (; sent < until; ++sent) data += EventLine(sent, now_us);
    return {EmulatorAction::Kind::kSend, data};
  });
  Sink sink;
  monitor_rfid_reader::DriverStatus st;
  RunDriver(&emulator, &sink, static_cast<size_t>(n), seconds + 10.0, &st);
  std::vector<double> lat = sink.latencies;
  std::sort(lat.begin(), lat.end());
  const auto pct = [&](double q) {
    return lat.empty() ? 0.0 : lat[std::min(lat.size() - 1, static_cast<size_t>(q * lat.size()))];
  };
  // Latency of the first and the last second: growth would show a building queue.
  double first = 0, last = 0;
  const size_t k = std::min(sink.latencies.size(), static_cast<size_t>(rate));
  for (size_t i = 0; i < k; ++i) first += sink.latencies[i] / k;
  for (size_t i = sink.latencies.size() - k; i < sink.latencies.size(); ++i)
    last += sink.latencies[i] / k;
  std::printf(
      "paced: %zu of %lld reads at %.0f reads/s for %.1f s; largest batch %llu; stamp-to-sink "
      "latency p50 %.2f ms, p99 %.2f ms, max %.2f ms; mean first second %.2f ms, last second "
      "%.2f ms; clock offset %.6f s, residual %.3f ms\n",
      sink.reads, n, rate, seconds, static_cast<unsigned long long>(st.max_batch), 1e3 * pct(0.5),
      1e3 * pct(0.99), 1e3 * (lat.empty() ? 0.0 : lat.back()), 1e3 * first, 1e3 * last,
      st.clock.offset_s, 1e3 * st.clock.residual_s);
}

int Usage(const std::string& m) {
  std::cerr << "bench_reader: " << m
            << "\nusage: bench_reader [--parse N] [--e2e N] [--paced_s S] [--rate R]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  long long parse_n = 200000, e2e_n = 200000;
  double paced_s = 5.0, rate = 2000.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return Usage("missing value after " + a);
    const std::string v = argv[++i];
    try {
      if (a == "--parse")
        parse_n = std::stoll(v);
      else if (a == "--e2e")
        e2e_n = std::stoll(v);
      else if (a == "--paced_s")
        paced_s = std::stod(v);
      else if (a == "--rate")
        rate = std::stod(v);
      else
        return Usage("unknown option " + a);
    } catch (const std::exception&) {
      return Usage("bad value for " + a);
    }
  }
  if (parse_n > 0) BenchParse(parse_n);
  if (e2e_n > 0) BenchEndToEnd(e2e_n);
  if (paced_s > 0 && rate > 0) BenchPaced(paced_s, rate);
  return 0;
}
