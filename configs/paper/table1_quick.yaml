estgraph: 1
name: table1_quick
description: >
  The README's main job: a short version of table1.yaml with the fast learners only (Fisher
  scoring and the augmented-state baseline, both relinearised) and the Theta-known oracle on
  5 runs of takeoff-510, started at 10x the true biases. Writes table1.md / table1.csv and
  the figures. SQUAREM is not among the fast learners on this problem (it needs ~1000
  E-steps here, docs/learners.md); the full table with every learner, the paper's
  1500-iteration column included, is table1.yaml.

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
      title: "Table 1 on takeoff-510, fast learners, 5 runs (table1_quick.yaml)"
      reference:
        label: "seed paper, Table 1, EM-UKF (their trajectory, 50 runs)"
        mean: [5.0e-2, 5.0e-2, 5.02e-2, 5.006e-5, 5.002e-5, 5.003e-5]
        variance: [3.0e-9, 2.0e-9, 1.3e-6, 6.8e-15, 6.1e-15, 7.9e-14]
        mse_horizontal: 126.9
        iterations: 1500

edges:
  - data -> model -> ukf -> urts
  - urts -> scoring -> table
  - urts -> augmented -> table
  - data -> oracle_model -> oracle_ukf -> oracle -> table

experiment:
  mode: monte_carlo
  runs: 5
  seed: 20240510
  threads: 0

outputs:
  directory: results/paper/table1_quick
