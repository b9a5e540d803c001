estgraph: 1
name: table1_all
description: >
  The seed paper's Table 1 on takeoff-510, every learner side by side on the same 50 runs
  (about 35 minutes on 2 cores; table1.yaml is the paper's column and the fast learners only)
  (the same simulated IMU and pseudoranges per run: every chain is bound to the one data
  node): the paper's own column (EM-UKF, block-alternating M-step, open loop, up to 1500
  iterations), EM-EKF, the full-inverse M-step of eq. (7) open and closed loop, SQUAREM,
  Fisher scoring, the augmented-state baseline, and the filter + smoother with Theta known
  (the oracle of the horizontal MSE). All learners start at 10x the true biases.
  sink.calibration_table writes table1.md / table1.csv and the figures (Figs. 1-2 per
  learner, horizontal error, observability per trajectory segment). Each learner's own
  config is next to this file; docs/learners.md discusses the figures.

nodes:
  data:
    plugin: source.ins_gnss_simulator
    params: { scenario: ../scenarios/takeoff-510.yaml }
  model:
    plugin: model.tight_ins_gps
    params:
      initial_parameters: [0.5, 0.5, 0.5, 5.0e-4, 5.0e-4, 5.0e-4]   # 10x the truth
  ukf:  { plugin: filter.ukf }
  urts: { plugin: smoother.urts }
  ekf:  { plugin: filter.ekf }
  rts:  { plugin: smoother.rts }

  em_ukf:            # the paper's column
    plugin: learner.em
    params: { m_step: block_alternating, blocks: [b_a, b_g], max_iterations: 1500, parameter_tolerance: 1.0e-9,
              relinearize_every: 0 }
  em_ekf:
    plugin: learner.em
    params: { m_step: block_alternating, blocks: [b_a, b_g], max_iterations: 1500, parameter_tolerance: 1.0e-9,
              relinearize_every: 0 }
  em_full_inverse:
    plugin: learner.em
    params: { m_step: full_inverse, max_iterations: 1500, parameter_tolerance: 1.0e-9, relinearize_every: 0 }
  em_closed_loop:
    plugin: learner.em
    params: { m_step: full_inverse, max_iterations: 1500, parameter_tolerance: 1.0e-9, relinearize_every: 50 }
  squarem:
    plugin: learner.em
    params: { m_step: full_inverse, acceleration: squarem, max_iterations: 300, parameter_tolerance: 1.0e-9,
              relinearize_every: 10 }
  scoring:
    plugin: learner.scoring
    params: { max_iterations: 20, step_tolerance: 1.0e-3, relinearize_every: 1, relinearize_at_start: false }
  augmented:
    plugin: learner.augmented_state
    params: { prior_sigma: [0.5, 0.5, 0.5, 5.0e-4, 5.0e-4, 5.0e-4], max_iterations: 3, relinearize_every: 1,
              relinearize_at_start: false }

  oracle_model:
    plugin: model.tight_ins_gps
    params:
      initial_parameters: &theta_true [5.0e-2, 5.0e-2, 5.0e-2, 5.0e-5, 5.0e-5, 5.0e-5]
      nominal_bias: *theta_true
  oracle_ukf: { plugin: filter.ukf }
  oracle:     { plugin: smoother.urts }

  table:
    plugin: sink.calibration_table
    params:
      oracle: oracle
      title: "Table 1 on takeoff-510: every learner, 50 runs, 10x initial biases (table1_all.yaml)"
      reference:
        label: "seed paper, Table 1, EM-UKF (their trajectory, 50 runs)"
        mean: [5.0e-2, 5.0e-2, 5.02e-2, 5.006e-5, 5.002e-5, 5.003e-5]
        variance: [3.0e-9, 2.0e-9, 1.3e-6, 6.8e-15, 6.1e-15, 7.9e-14]
        mse_horizontal: 126.9
        iterations: 1500

edges:
  - data -> model -> ukf -> urts
  - model -> ekf -> rts
  - urts -> em_ukf -> table
  - rts -> em_ekf -> table
  - urts -> em_full_inverse -> table
  - urts -> em_closed_loop -> table
  - urts -> squarem -> table
  - urts -> scoring -> table
  - urts -> augmented -> table
  - data -> oracle_model -> oracle_ukf -> oracle -> table

experiment:
  mode: monte_carlo
  runs: 50
  seed: 20240510
  threads: 0

outputs:
  directory: results/paper/table1_all
