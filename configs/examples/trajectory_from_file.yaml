estgraph: 1
name: trajectory_from_file
description: >
  Sensors simulated along a recorded path: source.ins_gnss_simulator reads the 5 Hz positions of
  configs/scenarios/recorded-drive.csv (scenario recorded-drive.yaml, `trajectory: { file: ... }`),
  makes them a smooth motion and derives the exact IMU along it (100 Hz, with biases and white
  noise); sink.open_loop_ins mechanizes the measured IMU without aiding and writes its error
  against the path to open_loop_ins_error.csv. Set ins.series=imu.true to mechanize the
  error-free IMU instead: it returns the recorded path to ~1e-6 m.

nodes:
  data:
    plugin: source.ins_gnss_simulator
    params:
      scenario: ../scenarios/recorded-drive.yaml
  ins:
    plugin: sink.open_loop_ins
    params:
      series: imu               # measured IMU; imu.true = error-free
      output_rate_hz: 10
      figure: true

edges:
  - data -> ins

experiment:
  mode: single
  seed: 20240611

outputs:
  directory: results/trajectory_from_file
