# SARFID estimate of one tag's position. Frame: the frame_id of the enclosing TagEstimateArray (map).
uint8 STATUS_OK = 0            # localized
uint8 STATUS_INSUFFICIENT = 1  # too few reads or too small an aperture: no position (fields zero)
uint8 STATUS_AMBIGUOUS = 2     # localized, but the matching function has a second peak or a very
                               # flat axis (see sigma); position is the best peak
string epc                     # EPC, upper-case hexadecimal
geometry_msgs/Point position   # tag position [m]
float64[9] covariance          # position covariance, row-major 3x3 [m^2]
geometry_msgs/Vector3 sigma    # per-axis standard deviation [m]
float64 quality                # NCC peak value of the matching function, 0..1
uint32 n_reads                 # reads used
uint32 n_antennas              # distinct antennas among the reads used
geometry_msgs/Vector3 aperture # synthetic aperture L_X, L_Y, L_Z: extent of the antenna positions [m]
uint8 status                   # STATUS_*
time first_read                # stamp of the first read used
time last_read                 # stamp of the last read used
