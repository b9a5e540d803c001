# A graph whose data file does not exist: `validate` must say so (it used to say "valid").
estgraph: 1
name: missing_input
nodes:
  data:  { plugin: source.csv_measurements, params: { path: no_such_data.csv } }
  model: { plugin: model.toy_random_walk, params: { q: 1.0, r: 0.25 } }
  kf:    { plugin: filter.toy_kalman }
edges:
  - data -> model -> kf
