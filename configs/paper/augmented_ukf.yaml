estgraph: 1
name: augmented_ukf
description: >
  The classical baseline: Theta appended to the UKF state with zero process noise (17 states),
  one filter + smoother pass per iteration; 3 passes, the INS relinearised at the previous
  estimate before each (the first pass runs on the raw open-loop INS, whose linearisation
  error is tens of metres). Prior sigma 10x the true biases.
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
  augmented:
    plugin: learner.augmented_state
    params:
      prior_sigma: [0.5, 0.5, 0.5, 5.0e-4, 5.0e-4, 5.0e-4]
      max_iterations: 3
      relinearize_every: 1
      # The first pass on bind()'s open-loop linearisation: from 10x the truth it is as good a
      # first step, and saves relinearising at a point never visited again.
      relinearize_at_start: false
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
      title: "Augmented-state UKF + URTS, relinearised, takeoff-510"
      reference: &paper
        label: "seed paper, Table 1, EM-UKF (their trajectory, 50 runs)"
        mean: [5.0e-2, 5.0e-2, 5.02e-2, 5.006e-5, 5.002e-5, 5.003e-5]
        variance: [3.0e-9, 2.0e-9, 1.3e-6, 6.8e-15, 6.1e-15, 7.9e-14]
        mse_horizontal: 126.9
        iterations: 1500

edges:
  - data -> model -> ukf -> urts -> augmented -> table
  - data -> oracle_model -> oracle_ukf -> oracle -> table

experiment:
  mode: monte_carlo
  runs: 50
  seed: 20240510
  threads: 0

outputs:
  directory: results/paper/augmented_ukf
