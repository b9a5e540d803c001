estgraph: 1
name: em_ekf
description: >
  The seed paper's EM-EKF comparison: the same block-alternating EM as em_ukf.yaml (open-loop
  linearisation, 10x initial biases, at most 1500 iterations, 50 runs) with the extended Kalman
  filter (analytic pseudorange Jacobian) and the RTS smoother (eqs. (17)-(18)) as E-step. The
  paper reports biased estimates and a horizontal MSE of 1.1e4 m^2 for EM-EKF; with our
  exact-linear error-state dynamics the EKF and the UKF differ only in the pseudorange update,
  so expect them to be close here (docs/learners.md).
nodes:
  data:
    plugin: source.ins_gnss_simulator
    params: { scenario: ../scenarios/takeoff-510.yaml }
  model:
    plugin: model.tight_ins_gps
    params:
      # EM starts at 10x the true biases [b_a x y z (m/s^2), b_g x y z (rad/s)].
      initial_parameters: [0.5, 0.5, 0.5, 5.0e-4, 5.0e-4, 5.0e-4]
  ekf: { plugin: filter.ekf }
  rts: { plugin: smoother.rts }
  em_ekf:
    plugin: learner.em
    params:
      m_step: block_alternating
      blocks: [b_a, b_g]
      max_iterations: 1500
      parameter_tolerance: 1.0e-9
      relinearize_every: 0          # the paper's open-loop linearisation
  oracle_model:
    plugin: model.tight_ins_gps
    params:
      initial_parameters: &theta_true [5.0e-2, 5.0e-2, 5.0e-2, 5.0e-5, 5.0e-5, 5.0e-5]
      nominal_bias: *theta_true
  oracle_ekf:  { plugin: filter.ekf }
  oracle:      { plugin: smoother.rts }
  table:
    plugin: sink.calibration_table
    params:
      oracle: oracle
      title: "EM-EKF, block-alternating M-step, open loop (seed paper, Table 1), takeoff-510"
      reference: &paper
        label: "seed paper, Table 1, EM-UKF (their trajectory, 50 runs)"
        mean: [5.0e-2, 5.0e-2, 5.02e-2, 5.006e-5, 5.002e-5, 5.003e-5]
        variance: [3.0e-9, 2.0e-9, 1.3e-6, 6.8e-15, 6.1e-15, 7.9e-14]
        mse_horizontal: 126.9
        iterations: 1500

edges:
  - data -> model -> ekf -> rts -> em_ekf -> table
  - data -> oracle_model -> oracle_ekf -> oracle -> table

experiment:
  mode: monte_carlo
  runs: 50
  seed: 20240510
  threads: 0

outputs:
  directory: results/paper/em_ekf
