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
      # Logging delay, added to the IMU stamps: -0.125 s upstream, -0.20 s measured here (yaw rate of the
      # gyro against the heading rate of the RTK track, best lag +0.075 s after -0.125 s; the filter's
      # NIS is smallest there too: docs/real_data.md).
      imu_time_offset: -0.20
      imu_skip_first_rows: 1            # as the upstream tools read the log
      imu_skip_last_rows: 1
      mounting_rpy_deg: [180, 0, 180]
      misalignment_rpy_deg: [-0.29, -6.60, 5.35]
      # White-noise densities measured in the car (static, engine running, first 33 s): Allan deviation
      # at tau = 1 s, RMS over the axes (x, y, z: 203, 1409, 1434 ug/sqrt(Hz); 0.051, 0.043, 0.0052
      # deg/s/sqrt(Hz)). The datasheet's 70 ug/sqrt(Hz) and 0.0038 deg/s/sqrt(Hz) are the sensor on a
      # bench; in the car vibration dominates (docs/real_data.md).
      accelerometer_noise_density: 1170   # ug/sqrt(Hz)
      gyro_noise_density: 0.039           # deg/s/sqrt(Hz)
      gnss_solution: ../../tests/data/drive-0708/gnss_1934_sf.pos
      gnss_quality: [1]
      lever_arm: [0, -0.05, 0]          # IMU -> antenna, forward/right/down (m)
  model:
    plugin: model.loose_ins_gps
    params:
      start_from_alignment: true
  # The same model for Fisher scoring (each learner gets its own model instance; a second node
  # keeps the chains apart in the outputs).
  model_scoring:
    plugin: model.loose_ins_gps
    params:
      start_from_alignment: true
  ukf:  { plugin: filter.ukf }
  ukf_scoring: { plugin: filter.ukf }
  scoring:
    plugin: learner.scoring
    params:
      max_iterations: 30
      relinearize_every: 1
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
  # The smoothed solution as RTKLIB .pos (rtkplot), KML and a PNG against the RTK track; Theta-hat
  # with its CRLB sigmas (<chain>_theta.md).
  solution:
    plugin: sink.navigation_solution
edges:
  - data -> model -> ukf -> urts -> em -> estimates
  - em -> summary
  - em -> solution
  - data -> model_scoring -> ukf_scoring -> scoring -> summary
  - scoring -> solution
experiment:
  mode: single
  seed: 1
outputs:
  directory: results/real/drive_0708_loose_em
