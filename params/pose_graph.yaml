# Pose-graph optimization (monitor_slam::PoseGraphOptions; docs/slam.md). Every key, at its default.
robust: switchable            # "switchable", "cauchy" or "none"
initial_guess: linear         # "linear" (SE(2) orientations then positions, SE(3) chordal) or "file"
loop_min_id_gap: 2            # links with |to - from| >= this are loop closures [ids]
switch_prior_sigma: 0.25      # std of the switch prior [-]; switch < 0.5 when link chi2 > 1/sigma^2
switch_accept_threshold: 0.5  # switches below this reject their link [-], (0, 1)
cauchy_scale: 1.0             # Cauchy kernel scale on the whitened error [-] ("cauchy")
outlier_chi2: 0.0             # chi2 gate for "cauchy" [-]; 0 = 99.9 % chi-square quantile
reoptimize_inliers: true      # final plain least squares on the accepted links
reinstate_chi2: 0.0           # rejected links below this chi2 at the final solution come back; 0 = 3 x 99.9 % quantile
planar: false                 # SE(3) graphs: optimize x, y, yaw only (3-DoF base)
max_iterations: 100           # per Ceres run
function_tolerance: 1.0e-10   # Ceres
gradient_tolerance: 1.0e-10   # Ceres
parameter_tolerance: 1.0e-10  # Ceres
num_threads: 1                # Ceres threads
