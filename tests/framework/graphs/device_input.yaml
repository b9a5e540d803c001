# A character device as a data file: refused before anything reads it (it never ends).
estgraph: 1
name: device_input
nodes:
  data:  { plugin: source.csv_measurements, params: { path: /dev/zero } }
  model: { plugin: model.toy_random_walk, params: { q: 1.0, r: 0.25 } }
  kf:    { plugin: filter.toy_kalman }
edges:
  - data -> model -> kf
