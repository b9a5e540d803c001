estgraph: 1
name: wrong_type
nodes:
  data:  { plugin: source.toy_random, params: { epochs: 2.5 } }
  model: { plugin: model.toy_random_walk, params: { q: "large" } }
  kf:    { plugin: filter.toy_kalman, params: { warn: yes } }
  csv:   { plugin: sink.toy_csv }
edges: ["data -> model -> kf -> csv"]
