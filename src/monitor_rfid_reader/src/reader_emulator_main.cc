// reader_emulator: an R700 IoT-interface emulator on 127.0.0.1 streaming synthetic reads, for
// rostests and demos.
//   reader_emulator [--port P] [--rate READS_PER_S] [--duration S] [--offset_s S] [--drift_ppm D]
//                   [--tags N] [--malformed_every N] [--drop_every N] [--username U]
//                   [--password P]
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "monitor_rfid_reader/reader_emulator.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;

double WallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int Usage(const std::string& message) {
  std::cerr << "reader_emulator: " << message
            << "\nusage: reader_emulator [--port P] [--rate R] [--duration S] [--offset_s S] "
               "[--drift_ppm D] [--tags N] [--malformed_every N] [--drop_every N] "
               "[--username U] [--password P]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using monitor_rfid_reader::EmulatorAction;
  monitor_rfid_reader::ReaderEmulator::Options eo;
  double rate = 200.0, duration = 0.0, offset_s = 0.0, drift_ppm = 0.0;
  int tags = 20, malformed_every = 0, drop_every = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("__", 0) == 0) continue;  // roslaunch's __name:= / __log:=
    if (i + 1 >= argc) return Usage("missing value after " + a);
    const std::string v = argv[++i];
    try {
      if (a == "--port")
        eo.port = std::stoi(v);
      else if (a == "--rate")
        rate = std::stod(v);
      else if (a == "--duration")
        duration = std::stod(v);
      else if (a == "--offset_s")
        offset_s = std::stod(v);
      else if (a == "--drift_ppm")
        drift_ppm = std::stod(v);
      else if (a == "--tags")
        tags = std::stoi(v);
      else if (a == "--malformed_every")
        malformed_every = std::stoi(v);
      else if (a == "--drop_every")
        drop_every = std::stoi(v);
      else if (a == "--username")
        eo.username = v;
      else if (a == "--password")
        eo.password = v;
      else
        return Usage("unknown option " + a);
    } catch (const std::exception&) {
      return Usage("bad value for " + a + ": " + v);
    }
  }
  if (!(rate > 0) || tags < 1) return Usage("--rate must be > 0 and --tags >= 1");
  monitor_rfid_reader::ReaderEmulator emulator(eo);
  const double t0 = WallNow();
  long long sent = 0;
  emulator.SetGenerator([&](int, int step) -> EmulatorAction {
    const double due = t0 + static_cast<double>(sent) / rate;
    if (duration > 0 && due > t0 + duration) return {EmulatorAction::Kind::kHold, ""};
    const double wait = due - WallNow();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    if (drop_every > 0 && step > 0 && step % drop_every == 0) {
      return {EmulatorAction::Kind::kDrop, ""};
    }
    const long long k = sent++;
    if (malformed_every > 0 && k % malformed_every == malformed_every - 1) {
      return {EmulatorAction::Kind::kSend, "{\"eventType\":\"tagInventory\",\"broken\n"};
    }
    const double t = WallNow();
    const auto reader_us = static_cast<std::int64_t>(
        std::llround((t0 - offset_s + (t - t0) * (1.0 + drift_ppm * 1e-6)) * 1e6));
    char epc[32];
    std::snprintf(epc, sizeof(epc), "E2801170%016llX", static_cast<unsigned long long>(k % tags));
    const int channels[] = {865700, 866300, 866900, 867500};
    return {EmulatorAction::Kind::kSend,
            monitor_rfid_reader::MakeTagEventLine(
                epc, 1 + static_cast<int>(k % 4), -5000 - static_cast<int>(k % 7) * 100,
                channels[(k / 4) % 4], std::fmod(static_cast<double>(k) * 7.3, 360.0), reader_us,
                reader_us)};
  });
  std::string error;
  if (!emulator.Start(&error)) {
    std::cerr << "reader_emulator: " << error << "\n";
    return 1;
  }
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::cout << "reader_emulator: listening on " << emulator.base_url() << std::endl;
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  emulator.Stop();
  std::cout << "reader_emulator: " << sent << " events sent on " << emulator.stream_connections()
            << " stream connections, " << emulator.starts() << " inventory starts" << std::endl;
  return 0;
}
