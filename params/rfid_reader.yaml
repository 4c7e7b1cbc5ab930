# Impinj R700 driver (monitor_rfid_reader_ros/RfidReaderNodelet); every key with its default.
# See docs/rfid_reader.md.
base_url: "https://192.168.1.100"  # reader address, http:// or https://
username: "root"                   # HTTP basic auth
password: "impinj"
verify_tls: false                  # check the reader certificate (self-signed by default)
preset_id: "monitor_sarfid"        # preset PUT and started by the driver
configure_preset: true             # false: start an existing preset of that id unchanged
rf_mode: 4                         # reader RF mode number (see the reader's /api/v1/openapi.json)
inventory_search_mode: "dual-target"  # single-target | dual-target | single-target-with-tagfocus |
                                      # single-target-b-to-a | dual-target-with-b-to-a-select
inventory_session: 0               # Gen2 session 0..3
estimated_tag_population: 16
extra_report_fields: []            # more tagInventory fields: epc xpcHex tid tidHex transmitPowerCdbm pc
stop_on_shutdown: true             # POST /api/v1/profiles/stop when the node stops
batch_period_s: 0.02               # RfidReadArray published at least this often [s] (0: per chunk)
max_batch_size: 500                # ... or when this many reads are pending
antennas:
  ports: [1, 2, 3, 4]                                         # reader ports
  frames: ["antenna_1", "antenna_2", "antenna_3", "antenna_4"]  # frame of each port
  transmit_power_dbm: [30.0, 30.0, 30.0, 30.0]                # per port [dBm], 10..33
reconnect:
  initial_backoff_s: 0.5           # first wait after a failure [s]
  max_backoff_s: 10.0              # cap [s]
  backoff_factor: 2.0
  connect_timeout_s: 3.0           # [s]
  request_timeout_s: 5.0           # REST calls [s]
  stream_idle_timeout_s: 35.0      # no byte for this long = stalled stream [s] (keep-alive: 30 s)
time_sync:
  window_s: 60.0                   # sliding window of the clock fit [s]
  bucket_s: 0.5                    # one minimum (receive - reader time) per bucket [s]
  min_fit_span_s: 5.0              # fit a drift only over this span or longer [s]
  max_drift_ppm: 500.0             # larger fitted drifts rejected [ppm]
  reset_threshold_s: 0.5           # offset jump treated as a reader clock step [s]
  latency_s: 0.0                   # known minimum network latency, subtracted [s]
processing:
  gap_threshold_s: 1.0             # reader-time gap between reads counted as a gap [s]
  duplicate_window: 4096           # recent (epc, port, time) keys remembered for duplicates
  min_frequency_hz: 840000000.0    # plausible channel band [Hz]
  max_frequency_hz: 960000000.0
