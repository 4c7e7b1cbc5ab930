# SARFID nodelet (monitor_sarfid_ros/SarfidNodelet): every key with its default; see
# docs/sarfid_ros.md. The solver and incremental sections are the core's (params/sarfid.yaml), with the
# same values (one read-selection rule for the live round and sarfid_offline: docs/sarfid.md).
map_frame:                     map          # frame of the antenna poses and of the estimates
tf_wait_s:                     1.0          # a read waits this long for its antenna pose on tf [s]
max_pending_reads:             20000        # reads waiting for tf beyond this: oldest dropped
tf_cache_s:                    30.0         # tf buffer length [s]
tick_period_s:                 0.2          # period of tf retries, burst checks and publishing [s]
publish_period_s:              1.0          # estimates republished at least this often [s]
interim_solve_s:               60.0         # every this long, solve every tag with new reads (0: off) [s]
inventory_file:                ""           # T.csv written on shutdown and ~save_inventory ("": none)
volume:                        ""           # fixed search box "xmin,xmax,ymin,ymax,zmin,zmax" ("": auto)
min_marker_size_m:             0.02         # marker spheres are at least this wide [m]
max_marker_size_m:             0.60         # marker spheres are at most this wide [m]
good_quality:                  0.6          # status ok and NCC peak >= this: green, else yellow (0..1)
read_marker_s:                 2.0          # reads of the last this long drawn at their antenna [s] (0: none)
read_rssi_weak_dbm:            -75.0        # read points: blue at this RSSI and below [dBm]
read_rssi_strong_dbm:          -45.0        # read points: red at this RSSI and above [dBm]
solver:
  method:                      sarfid       # sarfid | hologram (the plain per-channel baseline)
  min_reads:                   12           # fewer reads of a tag (after the RSSI window): status insufficient
  rssi_window_db:              15.0         # reads weaker than the tag's 90th-percentile RSSI by more: not used [dB]
  resolve_window_db:           25.0         # competing peaks: decided on the reads within this window of the 90th-percentile RSSI (<= rssi_window_db: off) [dB]
  min_window_reads:            24           # fewer reads in the RSSI window: solved on those of the resolve window (status insufficient still by min_reads)
  min_positions:               6            # fewer distinct antenna positions: insufficient
  min_phase_differences:       9            # fewer samples beyond one per (antenna, channel) sequence: insufficient
  min_aperture_m:              0.15         # largest aperture extent below this: insufficient [m]
  phase_center_offset_m:       0.0          # antenna phase centre moved along the boresight [m]
  channel_tolerance_hz:        1000.0       # frequencies closer than this are one channel [Hz]
  merge_distance_m:            0.005        # repeated reads closer than this are merged [m]
  outlier_phase_rad:           0.6          # reads this far from their merged group's mean phase are dropped [rad]
  rssi_weighting:              true         # weight positions by received amplitude (linear)
  rssi_weight_floor:           0.1          # minimum relative amplitude weight, 0..1
  max_aspect_deg:              180.0        # samples seeing a candidate further off boresight: unused [deg]
  max_range_m:                 3.0          # maximum read range [m]
  beam_half_angle_deg:         52.5         # half of the antenna HPBW (105 deg) [deg]
  beam_margin_deg:             30.0         # cone widened by this: tags are read outside the HPBW [deg]
  feasible_fraction:           0.7          # a cell is feasible in the widened beam and range of this fraction of positions
  retry_below_quality:         0.8          # an optimum with a lower NCC, or no feasible cell, is searched again over the feasible volume of the strong reads (0: never)
  feasible_window_db:          10.0         # strong reads: within this window of the 90th-percentile RSSI (>= rssi_window_db: no retry) [dB]
  feasibility_step_m:          0.2          # blocks tested for feasibility before the coarse grid [m]
  coarse_step_m:               0.1          # coarse grid step [m] (enlarged to respect max_coarse_cells)
  max_coarse_cells:            30000        # upper bound on the number of coarse cells evaluated
  coarse_max_samples:          200          # samples used on the coarse grid (evenly subsampled)
  coarse_subaperture_m:        0.3          # coarse function: sub-apertures of this length (0: whole) [m]
  level_count:                 3            # coarse-to-fine levels after the coarse grid (cells halved)
  level_keep:                  256          # cells kept (and split) at the first level, halved at each
  pso_seeds:                   8            # best separated cells of the last level, one sub-swarm each
  peak_separation_m:           0.1          # distinct peaks: regions this far apart kept at every level, seeds this far apart [m]
  refine_peaks:                2            # swarm optima refined by the Newton ascent (best first)
  pso_particles:               4            # particles per sub-swarm
  pso_iterations:              6            # PSO iterations
  pso_inertia:                 0.6          # velocity inertia
  pso_cognitive:               1.5          # pull towards the particle's best
  pso_social:                  1.5          # pull towards the sub-swarm's best
  seed:                        42           # RNG seed (the result is deterministic for a seed)
  refine_step_m:               0.01         # trust radius of the Newton refinement [m]
  refine_min_step_m:           0.0005       # refinement stops below this step [m]
  robust_iterations:           2            # IRLS passes re-weighting samples by their phase residual
  robust_scale_rad:            0.5          # Cauchy scale of the residual weights [rad]
  combine:                     magnitude    # magnitude | power: how sequence NCCs are summed
  hessian_step_m:              0.005        # finite-difference step of the peak curvature [m]
  min_phase_std_rad:           0.05         # floor of the phase noise used for the covariance [rad]
  ambiguous_sigma_m:           0.15         # any axis sigma above this: status ambiguous [m]
  ambiguous_peak_ratio:        0.95         # a second peak above this fraction of the best ...
  ambiguous_peak_distance_m:   0.15         # ... further than this: status ambiguous [m]
  hologram_step_m:             0.001        # hologram: final grid step (after a 1 cm pass) [m]
  balanced_aperture:                         # re-solve on the aperture balanced about the tag (docs/real_data.md)
    enabled:                   true         # re-solve each tag on its balanced aperture
    iterations:                4            # re-solve passes at most (stops when the read set is stable)
    search_radius_m:           0.25         # each pass searches this far around the previous estimate [m]
    min_half_width_m:          0.10         # a narrower symmetric window: all reads kept [m]
    min_extent_m:              0.05         # antennas whose positions span less than this: all reads kept [m]
    min_antenna_reads:         50           # antennas with fewer reads of the tag: all reads kept
incremental:
  burst_gap_s:                 2.0          # a tag's burst ends after this long without reads [s]
  resolve_aperture_gain_m:     0.20         # re-solve when a later pass extends the aperture by this [m]
  max_queue:                   64           # pending solve jobs; more are dropped (counted) and retried
  max_reads_per_tag:           20000        # oldest reads of a tag are discarded beyond this
