estgraph: 1
name: unknown_keys
nodes:
  data:  { plugin: source.toy_random }
  csv:   { plugin: sink.toy_csv }
edges: ["data -> csv"]
expriment: { runs: 3 }
outputs: { directroy: somewhere }
