# A Monte Carlo campaign on the test plugins: simulated random walk, Kalman filter, CSV sink.
estgraph: 1
name: toy_chain
description: "Random walk: simulated data, Kalman filter, CSV sink"
nodes:
  data:  { plugin: source.toy_random, params: { epochs: 30, drift: 0.2, missing_every: 7 } }
  model: { plugin: model.toy_random_walk, params: { q: 1.0, r: 0.25 } }
  kf:    { plugin: filter.toy_kalman, params: { warn: true } }
  csv:   { plugin: sink.toy_csv }
edges:
  - data -> model -> kf -> csv
  - data -> csv
experiment:
  mode: monte_carlo
  runs: 20
  seed: 12345
outputs:
  directory: results/toy_chain
