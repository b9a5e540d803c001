estgraph: 1
name: em_ukf
description: >
  The seed paper's EM-UKF column of Table 1 on our reference scenario takeoff-510: the
  constant IMU biases Theta = [b_a0, b_g0] of the tight INS/GPS error-state model (eqs. (1)-(2))
  by EM with the paper's block-alternating M-step (b_a0 with b_g0 fixed, then b_g0 with b_a0
  fixed), E-step = UKF (eqs. (8)-(16)) + unscented RTS smoother (eqs. (17)-(18)), linearised
  once around the raw open-loop INS (nominal_bias 0) as in the paper, started at 10x the true
  biases, at most 1500 iterations (the paper reports about 1500), 50 Monte Carlo runs. The chain
  'oracle' runs the same filter and smoother with Theta known (and the INS corrected with it):
  the reference of the horizontal position MSE. docs/learners.md explains why this column
  does not converge in 1500 iterations here, and which learners do.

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
  em_ukf:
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
  oracle_ukf:  { plugin: filter.ukf }
  oracle:      { plugin: smoother.urts }
  table:
    plugin: sink.calibration_table
    params:
      oracle: oracle
      title: "EM-UKF, block-alternating M-step, open loop (seed paper, Table 1), takeoff-510"
      reference: &paper
        label: "seed paper, Table 1, EM-UKF (their trajectory, 50 runs)"
        mean: [5.0e-2, 5.0e-2, 5.02e-2, 5.006e-5, 5.002e-5, 5.003e-5]
        variance: [3.0e-9, 2.0e-9, 1.3e-6, 6.8e-15, 6.1e-15, 7.9e-14]
        mse_horizontal: 126.9
        iterations: 1500

edges:
  - data -> model -> ukf -> urts -> em_ukf -> table
  - data -> oracle_model -> oracle_ukf -> oracle -> table

experiment:
  mode: monte_carlo
  runs: 50
  seed: 20240510
  threads: 0

outputs:
  directory: results/paper/em_ukf
