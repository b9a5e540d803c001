estgraph: 1
name: linear_gaussian_learners
description: >
  The learners side by side on the linear-Gaussian target of linear_gaussian.yaml, where the
  maximum-likelihood estimate is known in closed form (log p(Y|theta) is quadratic in theta):
  plain EM (eq. (7)), EM with the paper's block-alternating M-step, SQUAREM-accelerated EM,
  Fisher scoring and the augmented-state baseline, all started at 10x the true acceleration
  theta, next to the filter with theta known. sink.calibration_table writes table1.md / .csv
  (mean, variance and Cramer-Rao bound per component over the runs) and the figures.
  Expected: every learner reaches the same estimate (scoring in one step, EM in ~20
  iterations), variance/CRLB inside its 95 % interval.

# The system of linear_gaussian.yaml, written once (YAML anchor) and used twice.
nodes:
  truth:
    plugin: model.linear_gaussian
    params: &system
      state_names: ["x[m]", "y[m]", "vx[m/s]", "vy[m/s]"]
      parameter_names: ["ax[m/s^2]", "ay[m/s^2]"]
      A: [[1, 0, 0.5, 0],
          [0, 1, 0, 0.5],
          [0, 0, 1, 0],
          [0, 0, 0, 1]]
      B: [[0.125, 0],
          [0, 0.125],
          [0.5, 0],
          [0, 0.5]]
      theta: [0.2, -0.1]
      Q: [[0.004166666666666667, 0, 0.0125, 0],
          [0, 0.004166666666666667, 0, 0.0125],
          [0.0125, 0, 0.05, 0],
          [0, 0.0125, 0, 0.05]]
      H: [[1, 0, 0, 0],
          [0, 1, 0, 0]]
      R: [[1.0, 0.2],
          [0.2, 1.5]]
      x0: [0, 0, 1, 0.5]
      P0: [[10, 0, 0, 0],
           [0, 10, 0, 0],
           [0, 0, 1, 0],
           [0, 0, 0, 1]]
      # Every 5th epoch has no fix (a data gap the filter bridges by prediction only):
      observed_rows: [[0, 1], [0, 1], [0, 1], [0, 1], []]
  data:    { plugin: source.model_simulation, params: { epochs: 200, time_step: 0.5 } }
  model:   { plugin: model.linear_gaussian, params: *system }
  kf:      { plugin: filter.kalman }
  rts:     { plugin: smoother.rts }
  em:
    plugin: learner.em
    params: { m_step: full_inverse, initial_parameters: &start [2.0, -1.0], parameter_tolerance: 1.0e-10 }
  em_block:
    plugin: learner.em
    params: { m_step: block_alternating, initial_parameters: *start, parameter_tolerance: 1.0e-10 }
  squarem:
    plugin: learner.em
    params: { acceleration: squarem, initial_parameters: *start, parameter_tolerance: 1.0e-10 }
  scoring:
    plugin: learner.scoring
    params: { initial_parameters: *start }
  augmented:
    plugin: learner.augmented_state
    params: { initial_parameters: *start, prior_sigma: [100.0] }
  table:
    plugin: sink.calibration_table
    params: { oracle: rts, horizontal_states: ["x[m]", "y[m]"] }

edges:
  - truth -> data -> model -> kf -> rts
  - rts -> em -> table
  - rts -> em_block -> table
  - rts -> squarem -> table
  - rts -> scoring -> table
  - rts -> augmented -> table
  - rts -> table

experiment:
  mode: monte_carlo
  runs: 50
  seed: 20240601
  threads: 0

outputs:
  directory: results/linear_gaussian_learners
