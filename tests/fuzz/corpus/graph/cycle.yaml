estgraph: 1
name: cycle
nodes:
  data:  { plugin: source.toy_random }
  model: { plugin: model.toy_random_walk, params: { q: 1.0 } }
  kf:    { plugin: filter.toy_kalman }
  csv:   { plugin: sink.toy_csv }
edges:
  - data -> model -> kf -> csv
  - model -> data
