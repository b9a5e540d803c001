# Reference scenario takeoff-510 (DESIGN.md "Reference scenario", seed paper §4): trajectory and
# IMU part. A 510 s aircraft take-off from Toulouse-Blagnac runway 14R: alignment hold, take-off
# roll, rotation, climb, and turns in both directions at changing speed and height, so that with
# GNSS all six IMU biases are observable (heading changes separate horizontal accelerometer
# biases from tilt; accelerations make the heading error, hence the vertical gyro bias, visible;
# the vertical accelerometer bias shows directly in height).
# Format: plugins/source/ins_gnss_simulator/scenario_file.hpp. Angles in degrees where the key
# says _deg, everything else SI. Timeline (end times): hold 20 s, roll 55 s (75 m/s), rotation
# 59 s, lift-off/climb 65 s, turn right 100-140 s, level 150 s, accelerate to 110 m/s 180 s,
# left turn 180-230 s, climb 250-258 s, climbing right turn 298-368 s, level 378 s,
# slow down to 90 m/s 403 s, left turn 403-443 s, cruise to 510 s. Top height ~ 1.9 km.
scenario: 1
name: takeoff-510
description: "Aircraft take-off, climb and turns, 510 s; IMU 100 Hz with constant biases and white noise"
duration: 510
epochs: { rate_hz: 1 }          # GNSS epochs; pseudoranges are added by the gnss section
trajectory:
  start: { time: 0, latitude_deg: 43.6350, longitude_deg: 1.3610, height: 150.0,
           heading_deg: 143.0, speed: 0.0, pitch_deg: 0.0, roll_deg: 0.0 }
  segments:
    - { type: hold, duration: 20 }                                         # alignment, at rest
    - { type: accelerate, duration: 35, to_speed: 75, ramp: 3 }            # take-off roll
    - { type: pitch, duration: 4, to_pitch_deg: 10 }                       # rotation
    - { type: climb, duration: 6, to_flight_path_deg: 8, to_pitch_deg: 12, acceleration: 1.0, ramp: 2 }
    - { type: constant_velocity, duration: 35 }                            # initial climb
    - { type: turn, duration: 40, heading_change_deg: 90, ramp: 5 }        # right turn, coordinated
    - { type: level_off, duration: 10, to_pitch_deg: 3 }
    - { type: accelerate, duration: 30, to_speed: 110, ramp: 4 }
    - { type: turn, duration: 50, heading_change_deg: -120, ramp: 5 }      # left turn
    - { type: constant_velocity, duration: 20 }
    - { type: climb, duration: 8, to_flight_path_deg: 5, to_pitch_deg: 8 }
    - { type: constant_velocity, duration: 40 }
    - { type: turn, duration: 70, heading_change_deg: 180, ramp: 7 }       # climbing right turn
    - { type: level_off, duration: 10, to_pitch_deg: 3 }
    - { type: decelerate, duration: 25, to_speed: 90, ramp: 4 }
    - { type: turn, duration: 40, heading_change_deg: -90, ramp: 5 }       # left turn
    - { type: constant_velocity, duration: 67 }
imu:
  rate_hz: 100
  kind: rates                   # f_b [m/s^2], w_ib_b [rad/s] per sample
  errors:
    accelerometer_bias: 5.0e-2  # m/s^2, all axes (Θ: ba0)
    gyro_bias: 5.0e-5           # rad/s, all axes (Θ: bg0)
    accelerometer_noise: 1.0e-3 # m/s^2 per sample, 1 sigma
    gyro_noise: 1.0e-6          # rad/s per sample, 1 sigma
gnss:
  # GPS L1 C/A pseudoranges at the epochs (1 Hz): navigation/gnss_scenario.hpp.
  start_time: "2019-03-28 12:30:00"   # GPST of t = 0; 9-10 satellites above 10° over Toulouse
  constellation: broadcast            # the IGS broadcast ephemeris of that day
  navigation_file: ../../tests/data/gps-broadcast-2019-087/brdc0870.19n
  elevation_mask_deg: 10
  pseudorange_sigma: 8.0              # m, 1 sigma (seed paper §4)
  receiver_clock:                     # two-state random walk (TCXO, Groves 2013 §9.4.2.2)
    initial_bias: 0.0                 # m
    initial_bias_sigma: 100.0         # m, drawn per run
    initial_drift: 0.0                # m/s
    initial_drift_sigma: 1.0          # m/s, drawn per run
    bias_psd: 0.01                    # m^2/s
    drift_psd: 0.04                   # m^2/s^3
  ionosphere: false                   # no atmospheric delays: the paper's model has none
  troposphere: false
  initial_ins_error:                  # INS initial error after a GNSS-aided alignment, 1 sigma
    position: 5.0                     # m, north/east/down
    velocity: 0.1                     # m/s
    attitude_deg: [0.02, 0.02, 0.05]  # tilt about N, E; heading about D. A 0.2° heading error
                                      # makes the second-order terms ρ×(ρ×f) of the turns visible
                                      # (full-state NEES ≈ 13 instead of 11, tests/tight_ins_gps)
