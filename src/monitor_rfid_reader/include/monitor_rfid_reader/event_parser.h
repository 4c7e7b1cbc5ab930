// Parsing of the R700 IoT device interface event stream (GET /api/v1/data/stream, NDJSON, one
// JSON object per line), interface version 1.6 (Impinj Reader Configuration REST API 1.6.0,
// firmware 7.x/8.x). A tag report line looks like
//   {"timestamp":"2023-06-28T07:24:00.277766184Z","hostname":"impinj-14-2f-f4",
//    "eventType":"tagInventory","tagInventoryEvent":{"epcHex":"E2C451A3A5011FA00F354693",
//    "antennaPort":2,"peakRssiCdbm":-5750,"frequency":866900,"phaseAngle":208.82,
//    "lastSeenTime":"2023-06-28T07:24:00.225324Z"}}
// Units on the wire: peakRssiCdbm [cdBm], frequency [kHz], phaseAngle [deg, 0..360],
// lastSeenTime / timestamp ISO 8601 UTC. Converted to dBm, Hz, rad in [0, 2 pi), us.
#ifndef MONITOR_RFID_READER_EVENT_PARSER_H_
#define MONITOR_RFID_READER_EVENT_PARSER_H_

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "monitor_rfid_reader/tag_read.h"

namespace monitor_rfid_reader {

// "YYYY-MM-DDTHH:MM:SS[.fraction](Z|+hh:mm|-hh:mm)" -> microseconds since the Unix epoch (the
// fraction is truncated to microseconds). False on anything else.
bool ParseIso8601Us(std::string_view text, std::int64_t* us);
// Inverse, with 6 fraction digits and "Z" (for emulators and tests).
std::string FormatIso8601Us(std::int64_t us);

enum class EventKind {
  kRead,         // a complete tag read (all fields valid, port known)
  kKeepAlive,    // an empty line (the reader's CR-LF keep-alive)
  kOtherEvent,   // a well-formed event that is not a tag inventory event
  kMalformed,    // not JSON, a missing or mistyped field, a bad value (EPC not hex, phase out of
                 // range, implausible frequency, bad timestamp)
  kUnknownPort,  // a well-formed read from a port that is not configured
};

struct ParsedEvent {
  EventKind kind = EventKind::kMalformed;
  TagRead read;                    // kRead: all fields but stamp_s
  std::int64_t sent_time_us = -1;  // the event's "timestamp" (reader clock), -1 if absent
  std::string error;               // kMalformed / kUnknownPort: what is wrong (one line)
};

// Stateless and thread-compatible (const methods may run concurrently).
class EventParser {
 public:
  // port_frames: antenna port -> frame name.
  EventParser(std::map<int, std::string> port_frames, double min_frequency_hz,
              double max_frequency_hz);
  ParsedEvent Parse(std::string_view line) const;

 private:
  std::map<int, std::string> port_frames_;
  double min_frequency_hz_;
  double max_frequency_hz_;
};

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_EVENT_PARSER_H_
