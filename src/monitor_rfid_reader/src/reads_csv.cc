#include "monitor_rfid_reader/reads_csv.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "monitor_common/csv.h"

namespace monitor_rfid_reader {

std::vector<TagRead> LoadReadsCsv(const std::string& path, const PortFrameOptions& antennas) {
  constexpr double kTwoPi = 6.283185307179586;
  std::map<long long, std::string> frames;
  for (size_t i = 0; i < antennas.ports.size() && i < antennas.frames.size(); ++i) {
    frames[static_cast<long long>(antennas.ports[i])] = antennas.frames[i];
  }
  monitor_common::CsvReader csv(path,
                                {"t", "epc", "antenna", "frequency_hz", "phase_rad", "rssi_dbm"});
  const int c_t = csv.Column("t"), c_epc = csv.Column("epc"), c_ant = csv.Column("antenna");
  const int c_f = csv.Column("frequency_hz"), c_ph = csv.Column("phase_rad");
  const int c_rssi = csv.Column("rssi_dbm"), c_dop = csv.Column("doppler_hz");
  const int c_rt = csv.Column("reader_timestamp_us");
  std::vector<TagRead> reads;
  while (csv.Next()) {
    TagRead r;
    const double t = csv.Double(c_t);
    r.epc = csv.Str(c_epc);
    const long long port = csv.Int(c_ant);
    r.frequency_hz = csv.Double(c_f);
    r.phase_rad = csv.Double(c_ph);
    r.rssi_dbm = csv.Double(c_rssi);
    if (c_dop >= 0) r.doppler_hz = csv.Double(c_dop);
    if (!std::isfinite(t) || t < 0) throw monitor_common::InputError(csv.Where("t: must be >= 0"));
    if (r.epc.empty() || r.epc.size() % 2 != 0 ||
        !std::all_of(r.epc.begin(), r.epc.end(),
                     [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); })) {
      throw monitor_common::InputError(csv.Where("epc: not hex ('" + r.epc + "')"));
    }
    for (char& c : r.epc) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const auto it = frames.find(port);
    if (it == frames.end()) {
      throw monitor_common::InputError(
          csv.Where("antenna: port " + std::to_string(port) + " is not configured"));
    }
    if (!(r.phase_rad >= 0.0 && r.phase_rad <= kTwoPi)) {
      throw monitor_common::InputError(csv.Where("phase_rad: outside [0, 2 pi]"));
    }
    if (r.phase_rad >= kTwoPi) r.phase_rad = 0.0;
    if (!std::isfinite(r.frequency_hz) || r.frequency_hz <= 0 || !std::isfinite(r.rssi_dbm) ||
        !std::isfinite(r.doppler_hz)) {
      throw monitor_common::InputError(
          csv.Where("frequency_hz, rssi_dbm, doppler_hz: must be finite (frequency > 0)"));
    }
    r.antenna_port = static_cast<int>(port);
    r.frame_id = it->second;
    r.stamp_s = t;
    r.reader_time_us = c_rt >= 0 ? static_cast<std::uint64_t>(csv.Int(c_rt))
                                 : static_cast<std::uint64_t>(std::llround(t * 1e6));
    reads.push_back(std::move(r));
  }
  std::stable_sort(reads.begin(), reads.end(),
                   [](const TagRead& a, const TagRead& b) { return a.stamp_s < b.stamp_s; });
  return reads;
}

}  // namespace monitor_rfid_reader
