estgraph: 1
name: anchors
defaults: &walk { q: 1.0, r: 0.25, mixing: [[1, 0], [0, 1]] }
nodes:
  data:  { plugin: source.toy_random, params: { epochs: 0x1F, drift: -.inf } }
  model: { plugin: model.toy_random_walk, params: *walk }
  kf:    { plugin: filter.toy_kalman, params: { covariance_update: standard } }
  csv:   sink.toy_csv
edges: "data -> model -> kf -> csv"
experiment: { runs: 3, seed: 0o17, threads: 1 }
