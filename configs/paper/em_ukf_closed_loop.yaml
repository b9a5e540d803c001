estgraph: 1
name: em_ukf_closed_loop
description: >
  EM-UKF, full-inverse M-step, closed loop: every 50 iterations the nominal INS is
  re-mechanised with the current Theta removed from the IMU (model.tight_ins_gps's
  Relinearization, ~36 ms each against ~3 ms per E-step), so the error state stays small and
  the linearisation error that biases the open-loop estimate (15.5 bound-sigma on b_a_z on one
  run) goes away as EM approaches the truth. Plain EM is still slow (its rate is set by how
  much of the information about Theta the states carry, docs/learners.md): at most 1500
  iterations.
nodes:
  data:
    plugin: source.ins_gnss_simulator
    params: { scenario: ../scenarios/takeoff-510.yaml }
  model:
    plugin: model.tight_ins_gps
    params:
      # EM starts at 10x the true biases [b_a x y z (m/s^2), b_g x y z (rad/s)].
      initial_parameters: [0.5, 0.5, 0.5, 5.0e-4, 5.0e-4, 5.0e-4]
  ukf:  { plugin: filter.ukf }
  urts: { plugin: smoother.urts }
  em_closed_loop:
    plugin: learner.em
    params:
      m_step: full_inverse
      max_iterations: 1500
      parameter_tolerance: 1.0e-9
      relinearize_every: 50
  oracle_model:
    plugin: model.tight_ins_gps
    params:
      initial_parameters: &theta_true [5.0e-2, 5.0e-2, 5.0e-2, 5.0e-5, 5.0e-5, 5.0e-5]
      nominal_bias: *theta_true
  oracle_ukf:  { plugin: filter.ukf }
  oracle:      { plugin: smoother.urts }
  table:
    plugin: sink.calibration_table
    params:
      oracle: oracle
      title: "EM-UKF, full-inverse M-step, relinearised every 50 iterations, takeoff-510"
      reference: &paper
        label: "seed paper, Table 1, EM-UKF (their trajectory, 50 runs)"
        mean: [5.0e-2, 5.0e-2, 5.02e-2, 5.006e-5, 5.002e-5, 5.003e-5]
        variance: [3.0e-9, 2.0e-9, 1.3e-6, 6.8e-15, 6.1e-15, 7.9e-14]
        mse_horizontal: 126.9
        iterations: 1500

edges:
  - data -> model -> ukf -> urts -> em_closed_loop -> table
  - data -> oracle_model -> oracle_ukf -> oracle -> table

experiment:
  mode: monte_carlo
  runs: 50
  seed: 20240510
  threads: 0

outputs:
  directory: results/paper/em_ukf_closed_loop
