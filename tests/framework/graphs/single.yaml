# A graph that says it runs once: `--runs N` must not silently turn it into a campaign.
estgraph: 1
name: single
nodes:
  data:  { plugin: source.toy_random, params: { epochs: 10 } }
  model: { plugin: model.toy_random_walk, params: { q: 1.0 } }
  kf:    { plugin: filter.toy_kalman }
  csv:   { plugin: sink.toy_csv }
edges: ["data -> model -> kf -> csv"]
experiment:
  mode: single
  seed: 3
