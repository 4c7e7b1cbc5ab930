// The inventory preset the driver PUTs to /api/v1/profiles/inventory/presets/{preset_id}
// (IoT device interface 1.6 schema): one antennaConfigs entry per configured port with its
// transmit power, RF mode, search mode, session and tag population, and an eventConfig that
// reports every read at once (reportingIntervalSeconds 0) with the fields the driver needs.
#ifndef MONITOR_RFID_READER_PRESET_H_
#define MONITOR_RFID_READER_PRESET_H_

#include <string>

#include "monitor_rfid_reader/options.h"

namespace monitor_rfid_reader {

// The always-enabled tagInventory fields.
inline constexpr const char* kRequiredReportFields[] = {"epcHex",    "antennaPort", "peakRssiCdbm",
                                                        "frequency", "phaseAngle",  "lastSeenTime"};

std::string BuildPresetJson(const ReaderOptions& options);

// REST paths of the interface (relative to base_url).
std::string PresetPath(const std::string& preset_id);              // PUT
std::string StartPath(const std::string& preset_id);               // POST
inline constexpr const char* kStopPath = "/api/v1/profiles/stop";  // POST
inline constexpr const char* kStreamPath = "/api/v1/data/stream";  // GET (NDJSON)

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_PRESET_H_
