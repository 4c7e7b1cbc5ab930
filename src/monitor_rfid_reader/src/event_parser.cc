#include "monitor_rfid_reader/event_parser.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace monitor_rfid_reader {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool Digits(std::string_view s, size_t pos, size_t n, int* value) {
  if (pos + n > s.size()) return false;
  int v = 0;
  for (size_t i = pos; i < pos + n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
  }
  *value = v;
  return true;
}

// Days since 1970-01-01 of a proleptic Gregorian date (the era-based civil-calendar formula).
std::int64_t DaysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int yoe = y - static_cast<int>(era * 400);
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

bool IsHex(const std::string& s) {
  for (char c : s) {
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

const nlohmann::json* Field(const nlohmann::json& obj, const char* name) {
  const auto it = obj.find(name);
  return it == obj.end() || it->is_null() ? nullptr : &*it;
}

}  // namespace

bool ParseIso8601Us(std::string_view s, std::int64_t* us) {
  int y, mo, d, h, mi, sec;
  if (!Digits(s, 0, 4, &y) || s.size() < 20 || s[4] != '-' || !Digits(s, 5, 2, &mo) ||
      s[7] != '-' || !Digits(s, 8, 2, &d) || (s[10] != 'T' && s[10] != 't' && s[10] != ' ') ||
      !Digits(s, 11, 2, &h) || s[13] != ':' || !Digits(s, 14, 2, &mi) || s[16] != ':' ||
      !Digits(s, 17, 2, &sec)) {
    return false;
  }
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || sec > 60) return false;
  size_t pos = 19;
  std::int64_t frac_us = 0;
  if (pos < s.size() && s[pos] == '.') {
    ++pos;
    int n = 0;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
      if (n < 6) frac_us = frac_us * 10 + (s[pos] - '0');
      ++n;
      ++pos;
    }
    if (n == 0) return false;
    for (int i = n; i < 6; ++i) frac_us *= 10;
  }
  std::int64_t zone_s = 0;
  if (pos < s.size() && (s[pos] == 'Z' || s[pos] == 'z')) {
    ++pos;
  } else if (pos < s.size() && (s[pos] == '+' || s[pos] == '-')) {
    int zh, zm;
    const bool colon = pos + 3 < s.size() && s[pos + 3] == ':';
    if (!Digits(s, pos + 1, 2, &zh) || !Digits(s, pos + (colon ? 4 : 3), 2, &zm)) return false;
    zone_s = (s[pos] == '+' ? 1 : -1) * (zh * 3600 + zm * 60);
    pos += colon ? 6 : 5;
  } else {
    return false;
  }
  if (pos != s.size()) return false;
  const std::int64_t seconds = DaysFromCivil(y, mo, d) * 86400 + h * 3600 + mi * 60 + sec - zone_s;
  *us = seconds * 1000000 + frac_us;
  return true;
}

std::string FormatIso8601Us(std::int64_t us) {
  std::int64_t secs = us >= 0 ? us / 1000000 : -((-us + 999999) / 1000000);
  const std::int64_t frac = us - secs * 1000000;
  std::int64_t days = secs >= 0 ? secs / 86400 : -((-secs + 86399) / 86400);
  std::int64_t rem = secs - days * 86400;
  // Civil date from days since the epoch (inverse of DaysFromCivil).
  days += 719468;
  const std::int64_t era = (days >= 0 ? days : days - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(days - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  const std::int64_t y = static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04lld-%02u-%02uT%02d:%02d:%02d.%06lldZ",
                static_cast<long long>(y), m, d, static_cast<int>(rem / 3600),
                static_cast<int>(rem / 60 % 60), static_cast<int>(rem % 60),
                static_cast<long long>(frac));
  return buf;
}

EventParser::EventParser(std::map<int, std::string> port_frames, double min_frequency_hz,
                         double max_frequency_hz)
    : port_frames_(std::move(port_frames)),
      min_frequency_hz_(min_frequency_hz),
      max_frequency_hz_(max_frequency_hz) {}

ParsedEvent EventParser::Parse(std::string_view line) const {
  ParsedEvent ev;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) {
    line.remove_suffix(1);
  }
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
  if (line.empty()) {
    ev.kind = EventKind::kKeepAlive;
    return ev;
  }
  const auto fail = [&ev](const std::string& what) {
    ev.kind = EventKind::kMalformed;
    ev.error = what;
    return ev;
  };
  const nlohmann::json j = nlohmann::json::parse(line.begin(), line.end(), nullptr, false);
  if (j.is_discarded()) return fail("not valid JSON");
  if (!j.is_object()) return fail("not a JSON object");
  if (const auto* ts = Field(j, "timestamp")) {
    std::int64_t us;
    if (!ts->is_string() || !ParseIso8601Us(ts->get_ref<const std::string&>(), &us)) {
      return fail("timestamp: not an ISO 8601 time");
    }
    ev.sent_time_us = us;
  }
  const auto* type = Field(j, "eventType");
  const auto* tag = Field(j, "tagInventoryEvent");
  if (type && !type->is_string()) return fail("eventType: not a string");
  if (!tag) {
    if (type && type->get_ref<const std::string&>() != "tagInventory") {
      ev.kind = EventKind::kOtherEvent;
      return ev;
    }
    return fail("tagInventoryEvent: missing");
  }
  if (!tag->is_object()) return fail("tagInventoryEvent: not an object");
  const nlohmann::json& t = *tag;

  const auto* epc = Field(t, "epcHex");
  if (!epc) return fail("epcHex: missing");
  if (!epc->is_string()) return fail("epcHex: not a string");
  std::string e = epc->get<std::string>();
  if (e.empty() || e.size() % 2 != 0 || !IsHex(e)) return fail("epcHex: not hex ('" + e + "')");
  for (char& c : e) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));

  const auto* port = Field(t, "antennaPort");
  if (!port) return fail("antennaPort: missing");
  if (!port->is_number_integer()) return fail("antennaPort: not an integer");
  const auto* rssi = Field(t, "peakRssiCdbm");
  if (!rssi) return fail("peakRssiCdbm: missing");
  if (!rssi->is_number()) return fail("peakRssiCdbm: not a number");
  const auto* freq = Field(t, "frequency");
  if (!freq) return fail("frequency: missing");
  if (!freq->is_number()) return fail("frequency: not a number");
  const auto* phase = Field(t, "phaseAngle");
  if (!phase) return fail("phaseAngle: missing");
  if (!phase->is_number()) return fail("phaseAngle: not a number");
  const auto* seen = Field(t, "lastSeenTime");
  if (!seen) return fail("lastSeenTime: missing");
  std::int64_t seen_us;
  if (!seen->is_string() || !ParseIso8601Us(seen->get_ref<const std::string&>(), &seen_us)) {
    return fail("lastSeenTime: not an ISO 8601 time");
  }
  if (seen_us < 0) return fail("lastSeenTime: before 1970");

  TagRead& r = ev.read;
  r.epc = std::move(e);
  r.antenna_port = port->get<int>();
  r.rssi_dbm = rssi->get<double>() / 100.0;
  r.frequency_hz = freq->get<double>() * 1000.0;
  const double phase_deg = phase->get<double>();
  r.reader_time_us = static_cast<std::uint64_t>(seen_us);
  if (!std::isfinite(r.rssi_dbm) || r.rssi_dbm < -150.0 || r.rssi_dbm > 30.0) {
    return fail("peakRssiCdbm: out of range (" + std::to_string(rssi->get<double>()) + ")");
  }
  if (!(r.frequency_hz >= min_frequency_hz_ && r.frequency_hz <= max_frequency_hz_)) {
    return fail("frequency: " + std::to_string(freq->get<double>()) +
                " kHz outside the configured band");
  }
  if (!(phase_deg >= 0.0 && phase_deg <= 360.0)) {
    return fail("phaseAngle: " + std::to_string(phase_deg) + " deg outside [0, 360]");
  }
  r.phase_rad = phase_deg * (kPi / 180.0);
  if (r.phase_rad >= 2.0 * kPi) r.phase_rad = 0.0;

  const auto it = port_frames_.find(r.antenna_port);
  if (it == port_frames_.end()) {
    ev.kind = EventKind::kUnknownPort;
    ev.error = "antennaPort " + std::to_string(r.antenna_port) + " is not configured";
    return ev;
  }
  r.frame_id = it->second;
  ev.kind = EventKind::kRead;
  return ev;
}

}  // namespace monitor_rfid_reader
