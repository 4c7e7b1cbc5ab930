// One tag read in the stack's units, as the driver and the replay source produce it.
#ifndef MONITOR_RFID_READER_TAG_READ_H_
#define MONITOR_RFID_READER_TAG_READ_H_

#include <cstdint>
#include <string>

namespace monitor_rfid_reader {

struct TagRead {
  double stamp_s = 0.0;              // read time on the host (ROS) clock [s since the epoch]
  std::string frame_id;              // antenna frame of the port (antenna_1..antenna_4)
  std::string epc;                   // EPC, upper-case hex, no separators
  int antenna_port = 0;              // reader antenna port, 1..32
  double frequency_hz = 0.0;         // channel carrier frequency [Hz]
  double phase_rad = 0.0;            // backscatter phase [rad], in [0, 2 pi)
  double rssi_dbm = 0.0;             // peak RSSI [dBm]
  double doppler_hz = 0.0;           // Doppler shift [Hz]; 0 when the reader does not report it
  std::uint64_t reader_time_us = 0;  // the reader's own timestamp of the read [us since the epoch]
};

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_TAG_READ_H_
