# Replay of a reads CSV (monitor_rfid_reader_ros/RfidReplayNodelet); every key with its default.
reads_csv: ""           # t,epc,antenna,frequency_hz,phase_rad,rssi_dbm (required)
rate: 1.0               # playback speed factor
loop: false             # start over at the end
use_csv_time: false     # stamp = CSV t (sim time); false: shifted so the first read is "now"
start_delay_s: 0.5      # wait before the first read [s]
batch_period_s: 0.02    # reads due within this period share one RfidReadArray [s]
antennas:
  ports: [1, 2, 3, 4]
  frames: ["antenna_1", "antenna_2", "antenna_3", "antenna_4"]
