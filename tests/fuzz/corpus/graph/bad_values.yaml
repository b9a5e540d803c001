# Several parameter problems at once: all must be reported.
estgraph: 1
name: bad_values
nodes:
  data:  { plugin: source.toy_random, params: { epochs: 0, dimension: 1 } }
  model:
    plugin: model.toy_random_walk
    params:
      q: 1.0
      mixing: [[1, 0], [0]]
  kf:    { plugin: filter.toy_kalman, params: { covariance_update: josef } }
  csv:   { plugin: sink.toy_csv }
edges: ["data -> model -> kf -> csv"]
