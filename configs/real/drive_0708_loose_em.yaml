estgraph: 1
name: drive_0708_loose_em
description: >
  Loosely coupled INS/GNSS calibration on real data: the drive-0708 car log (TDK ICM-45686
  consumer MEMS IMU at 100 Hz, 549 s) aided by the receiver's RTK positions (RTKLIB .pos, Q = 1
  only, cm-level), EM-UKF accelerated by SQUAREM, relinearised at every cycle, from the static
  gyro mean of the alignment. Mounting, lever arm, time offset and noise densities from the
  upstream configuration (tests/data/drive-0708/README.md, docs/real_data.md).
nodes:
  data:
    plugin: source.ins_gnss_files
    params:
      imu: ../../tests/data/drive-0708/imu_1934.csv
      imu_fields: [acc_x, acc_y, acc_z, gyro_x, gyro_y, gyro_z, t]
      imu_kind: rates
      accelerometer_unit: g
      gyro_unit: deg/s
      imu_time_scale: 1.0e-3            # the time field counts milliseconds
      imu_time_tag: ../../tests/data/drive-0708/imu_1934.csv.tag
      imu_time_offset: -0.125           # logging delay, added to the IMU stamps
      imu_skip_first_rows: 1            # as the upstream tools read the log
      imu_skip_last_rows: 1
      mounting_rpy_deg: [180, 0, 180]
      misalignment_rpy_deg: [-0.29, -6.60, 5.35]
      accelerometer_noise_density: 70     # ug/sqrt(Hz)
      gyro_noise_density: 0.0038          # deg/s/sqrt(Hz)
      gnss_solution: ../../tests/data/drive-0708/gnss_1934_sf.pos
      gnss_quality: [1]
      lever_arm: [0, -0.05, 0]          # IMU -> antenna, forward/right/down (m)
  model:
    plugin: model.loose_ins_gps
    params:
      start_from_alignment: true
  ukf:  { plugin: filter.ukf }
  urts: { plugin: smoother.urts }
  em:
    plugin: learner.em
    params:
      m_step: full_inverse
      acceleration: squarem
      max_iterations: 100
      parameter_tolerance: 1.0e-9
      relinearize_every: 1
  estimates:
    plugin: sink.estimates_csv
  # Theta-hat with its Cramer-Rao standard errors (metrics.csv: em.theta.*, em.theta_crlb_sigma.*).
  summary:
    plugin: sink.summary_metrics
edges:
  - data -> model -> ukf -> urts -> em -> estimates
  - em -> summary
experiment:
  mode: single
  seed: 1
outputs:
  directory: results/real/drive_0708_loose_em
