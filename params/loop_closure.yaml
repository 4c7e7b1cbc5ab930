# Appearance loop closure (monitor_slam::LoopClosureOptions; docs/slam.md). Every key, at its default.
max_features: 500            # ORB keypoints kept per keyframe
fast_threshold: 20           # ORB FAST threshold [grey levels]
new_word_max_distance: 50    # farther than this from every word: a new word [bits]
hash_tables: 8               # LSH tables of the vocabulary
hash_bits: 13                # bits per LSH key
recent_exclusion: 10         # keyframes just before the query not considered
max_hypotheses: 5            # hypotheses reported per keyframe
min_score: 0.05              # tf-idf cosine similarity to be a hypothesis [0, 1]
temporal_consistency: 1      # previous keyframes that must agree
temporal_window: 3           # agreement distance between matches [keyframes]
max_verifications: 3         # candidates verified geometrically per keyframe
min_inliers: 25              # RANSAC inliers to accept
ratio_test: 0.8              # descriptor ratio test
ransac_threshold_px: 3.0     # RANSAC reprojection / epipolar threshold [px]
working_memory_size: 2000    # keyframes searchable at once
retrieval_radius: 5          # keyframes retrieved around an accepted match
fx: 0.0                      # camera [px]; 0 = unknown (fundamental-matrix verification, no PnP)
fy: 0.0                      # [px]
cx: 0.0                      # [px]
cy: 0.0                      # [px]
depth_scale: 5000.0          # raw depth units per metre
max_depth_m: 6.0             # depth readings beyond this are ignored [m]
