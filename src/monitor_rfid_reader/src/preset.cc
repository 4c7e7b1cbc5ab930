#include "monitor_rfid_reader/preset.h"

#include <cmath>

#include <nlohmann/json.hpp>

namespace monitor_rfid_reader {

std::string PresetPath(const std::string& preset_id) {
  return "/api/v1/profiles/inventory/presets/" + preset_id;
}

std::string StartPath(const std::string& preset_id) { return PresetPath(preset_id) + "/start"; }

std::string BuildPresetJson(const ReaderOptions& o) {
  nlohmann::json tag_inventory = {
      {"tagReporting",
       {{"reportingIntervalSeconds", 0},
        {"antennaIdentifier", "antennaPort"},
        {"tagIdentifier", "epc"}}},
  };
  for (const char* f :
       {"epc", "epcHex", "xpcHex", "tid", "tidHex", "antennaPort", "transmitPowerCdbm",
        "peakRssiCdbm", "frequency", "pc", "lastSeenTime", "phaseAngle"}) {
    tag_inventory[f] = "disabled";
  }
  for (const char* f : kRequiredReportFields) tag_inventory[f] = "enabled";
  for (const auto& f : o.extra_report_fields) tag_inventory[f] = "enabled";

  nlohmann::json antennas = nlohmann::json::array();
  for (size_t i = 0; i < o.antennas.ports.size(); ++i) {
    antennas.push_back({
        {"antennaPort", static_cast<int>(o.antennas.ports[i])},
        {"transmitPowerCdbm",
         static_cast<int>(std::lround(o.antennas.transmit_power_dbm[i] * 100))},
        {"rfMode", o.rf_mode},
        {"inventorySearchMode", o.inventory_search_mode},
        {"inventorySession", o.inventory_session},
        {"estimatedTagPopulation", o.estimated_tag_population},
    });
  }
  const nlohmann::json preset = {
      {"eventConfig", {{"common", {{"hostname", "disabled"}}}, {"tagInventory", tag_inventory}}},
      {"antennaConfigs", antennas},
  };
  return preset.dump();
}

}  // namespace monitor_rfid_reader
