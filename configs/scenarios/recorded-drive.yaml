# A scenario along a recorded path: the trajectory is read from recorded-drive.csv (time-stamped
# positions, 5 Hz) instead of analytic segments, splined into a smooth motion (natural quintic
# spline through the ECEF positions; attitude from the track, since the file has none), and the
# simulator derives the exact IMU along it and adds the errors below.
# Format: plugins/source/ins_gnss_simulator/scenario_file.hpp; the columns:
# sdk/navigation/include/estgraph/navigation/trajectory_text_file.hpp; docs/real_data.md,
# "Simulating sensors along a recorded path".
scenario: 1
name: recorded-drive
description: "A 120 s drive near Toulouse from 5 Hz positions; IMU 100 Hz with biases and white noise"
epochs: { rate_hz: 1 }
trajectory:
  file: recorded-drive.csv            # relative to this file
  columns: [t, lat_deg, lon_deg, h, -]  # the fifth field (fix quality) is ignored
  header_lines: 1                     # the column names
  # duration: 60                      # optional: simulate only the first 60 s
imu:
  rate_hz: 100
  kind: rates
  errors:
    accelerometer_bias: 2.0e-2        # m/s^2, all axes
    gyro_bias: 2.0e-5                 # rad/s, all axes
    accelerometer_noise: 1.0e-3       # m/s^2 per sample, 1 sigma
    gyro_noise: 1.0e-6                # rad/s per sample, 1 sigma
