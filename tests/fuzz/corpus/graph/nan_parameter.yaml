estgraph: 1
name: nan_parameter
nodes:
  data:  { plugin: source.toy_random }
  model: { plugin: model.toy_random_walk, params: { q: .nan } }
  kf:    { plugin: filter.toy_kalman }
  csv:   { plugin: sink.toy_csv }
edges: ["data -> model -> kf -> csv"]
