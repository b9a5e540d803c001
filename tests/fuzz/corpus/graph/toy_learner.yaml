# A learner chain: the host gives the learner its own model/filter and re-runs the filter at Θ̂.
estgraph: 1
name: toy_learner
nodes:
  data:  { plugin: source.toy_random, params: { epochs: 200, drift: 0.5, process_sigma: 0.1 } }
  model: { plugin: model.toy_random_walk, params: { q: 0.01, r: 0.25, theta: 0.0 } }
  kf:    { plugin: filter.toy_kalman }
  em:    { plugin: learner.toy_drift, params: { iterations: 30 } }
  csv:   { plugin: sink.toy_csv }
edges:
  - data -> model -> kf -> em -> csv
  - kf -> csv
experiment: { mode: monte_carlo, runs: 4, seed: 7 }
