estgraph: 1
name: toy_sweep
nodes:
  data:  { plugin: source.toy_random, params: { epochs: 20 } }
  model: { plugin: model.toy_random_walk, params: { q: 1.0 } }
  kf:    { plugin: filter.toy_kalman }
  csv:   { plugin: sink.toy_csv, params: { reference: toy_chain.yaml } }
edges: ["data -> model -> kf -> csv", "data -> csv"]
experiment:
  mode: monte_carlo
  runs: 3
  seed: 99
  sweep: { parameter: model.q, values: [0.5, 1.0, 2.0] }
