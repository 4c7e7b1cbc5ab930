"""monitor_eval: evaluation of MONITOR runs (trajectory ATE/RPE, tag errors, inventory, reports).

Pure Python 3 with numpy (and matplotlib for plots); no ROS imports.
"""
