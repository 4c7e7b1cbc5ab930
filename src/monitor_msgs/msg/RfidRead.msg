# One tag read of the UHF-RFID reader (Impinj R700 or the simulator).
# header.stamp: the read time on the ROS clock (reader time mapped to ROS time by the driver).
# header.frame_id: the antenna frame that made the read (antenna_1 .. antenna_4); its origin is the
# antenna's phase center.
Header header
string epc                  # EPC, upper-case hexadecimal, no separators
uint8 antenna_port          # reader antenna port, 1..4
float64 frequency_hz        # channel carrier frequency [Hz]
float64 phase_rad           # backscatter phase as the reader reports it [rad], in [0, 2 pi)
float32 rssi_dbm            # peak RSSI [dBm]
float32 doppler_hz          # Doppler shift [Hz]
uint64 reader_timestamp_us  # the reader's own timestamp of the read [us]
