# The run profile (--profile) on the test plugins: filter.phased_work waits 20 ms in phase
# "outer" (8 ms of it in "outer/inner") and 5 ms outside its phases, so the nodes dominate.
estgraph: 1
name: profiled
nodes:
  data:  { plugin: source.toy_random, params: { epochs: 20 } }
  model: { plugin: model.toy_random_walk, params: { q: 1.0 } }
  kf:    { plugin: filter.phased_work }
  csv:   { plugin: sink.toy_csv }
edges: ["data -> model -> kf -> csv"]
experiment: { mode: monte_carlo, runs: 4, seed: 1 }
outputs: { directory: results/profiled }
