estgraph: 1
name: scoring_ukf
description: >
  Fisher scoring (Gauss-Newton on the whitened innovations): the sensitivities of the UKF's
  innovations to Theta through its own gains and statistical linearisation, Theta <- Theta +
  I^-1 g with step halving, relinearised at every iteration; the Fisher information I gives
  the Cramer-Rao bound. Reaches the maximum in a handful of filter passes from 10x.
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
  scoring:
    plugin: learner.scoring
    params:
      max_iterations: 20
      step_tolerance: 1.0e-3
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
      title: "Fisher scoring on the UKF innovations, relinearised, takeoff-510"
      reference: &paper
        label: "seed paper, Table 1, EM-UKF (their trajectory, 50 runs)"
        mean: [5.0e-2, 5.0e-2, 5.02e-2, 5.006e-5, 5.002e-5, 5.003e-5]
        variance: [3.0e-9, 2.0e-9, 1.3e-6, 6.8e-15, 6.1e-15, 7.9e-14]
        mse_horizontal: 126.9
        iterations: 1500

edges:
  - data -> model -> ukf -> urts -> scoring -> table
  - data -> oracle_model -> oracle_ukf -> oracle -> table

experiment:
  mode: monte_carlo
  runs: 50
  seed: 20240510
  threads: 0

outputs:
  directory: results/paper/scoring_ukf
