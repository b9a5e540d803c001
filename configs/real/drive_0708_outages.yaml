estgraph: 1
name: drive_0708_outages
description: >
  GNSS outage test on the drive-0708 car log (loosely coupled on the RTK positions): in 9 windows of
  30 s the fixes are withheld and the INS coasts; the horizontal error at each window's end against
  the withheld RTK fix, for Theta = 0 (no bias compensation), Theta = the alignment's static gyro mean
  (b_a = 0), Theta-hat from Fisher scoring on the whole drive, and Theta-hat from the first half
  (fixes after 274 s left out) evaluated on the 5 windows of the second half (cross-validation).
  Data as configs/real/drive_0708_loose_em.yaml; docs/real_data.md.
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
  # Theta = 0, linearised at 0: the uncalibrated INS.
  model_zero:
    plugin: model.loose_ins_gps
  # Theta = [0, static gyro mean]: what the alignment alone gives.
  model_alignment:
    plugin: model.loose_ins_gps
    params: { start_from_alignment: true }
  model_whole:
    plugin: model.loose_ins_gps
    params: { start_from_alignment: true }
  model_first_half:
    plugin: model.loose_ins_gps
    params:
      start_from_alignment: true
      outages: [[274, 10000]]        # the second half is left out of the estimate
  ukf_zero: { plugin: filter.ukf }
  ukf_alignment: { plugin: filter.ukf }
  ukf_whole: { plugin: filter.ukf }
  ukf_first_half: { plugin: filter.ukf }
  whole_drive:
    plugin: learner.scoring
    params: { max_iterations: 30, relinearize_every: 1 }
  first_half:
    plugin: learner.scoring
    params: { max_iterations: 30, relinearize_every: 1 }
  outages:
    plugin: sink.outage_test
    params:
      windows: [[60, 90], [115, 145], [170, 200], [225, 255],
                [280, 310], [335, 365], [390, 420], [445, 475], [500, 530]]
      evaluate_on: whole_drive
      title: "drive-0708: GNSS outages of 30 s, horizontal error at the end of each outage"
  summary:
    plugin: sink.summary_metrics
edges:
  - data -> model_zero -> ukf_zero -> outages
  - data -> model_alignment -> ukf_alignment -> outages
  - data -> model_whole -> ukf_whole -> whole_drive -> outages
  - data -> model_first_half -> ukf_first_half -> first_half -> outages
  - whole_drive -> summary
  - first_half -> summary
experiment:
  mode: single
  seed: 1
outputs:
  directory: results/real/drive_0708_outages
