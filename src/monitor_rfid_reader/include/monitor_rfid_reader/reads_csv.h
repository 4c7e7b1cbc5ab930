// Reads CSV of the offline tools (sarfid_offline): header t,epc,antenna,frequency_hz,phase_rad,
// rssi_dbm; t [s], phase [rad] in [0, 2 pi], frequency [Hz], RSSI [dBm]. Optional columns
// doppler_hz and reader_timestamp_us are used when present.
#ifndef MONITOR_RFID_READER_READS_CSV_H_
#define MONITOR_RFID_READER_READS_CSV_H_

#include <string>
#include <vector>

#include "monitor_rfid_reader/options.h"
#include "monitor_rfid_reader/tag_read.h"

namespace monitor_rfid_reader {

// Loads all reads, sorted by t (stable). Throws monitor_common::InputError "file:line: what" on
// a malformed record: a non-hex EPC, an antenna port not in `antennas` (never guessed), a phase
// outside [0, 2 pi], a non-finite number. stamp_s = t; reader_time_us = t in us unless given.
std::vector<TagRead> LoadReadsCsv(const std::string& path, const PortFrameOptions& antennas);

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_READS_CSV_H_
