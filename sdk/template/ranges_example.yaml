# The template's model plugin, model.template_ranges, on the example data in data/: ranges to
# 4 anchors read from a CSV file (one row per epoch; an empty cell is a range not measured, so
# m_t changes), anchor positions from a second file, UKF + URTS. As a check, the same data
# also go through estgraph's own model.range_bearing (ranges only: sensor k's range has id 2k),
# and the anchors also come as side data joined to each range from data/anchor_table.csv: all
# three chains must give the same log-likelihood.
#   ESTGRAPH_PLUGIN_PATH=<plugin prefix>/lib/estgraph/plugins estgraph run ranges_example.yaml
estgraph: 1
name: template_ranges_example
nodes:
  data:
    plugin: source.csv_measurements
    params: { path: data/ranges.csv, measurement_columns: [r0, r1, r2, r3], truth_columns: [p_x, p_y, v_x, v_y] }
  model:
    plugin: model.template_ranges
    params:
      anchors: { file: data/anchors.csv }   # the host reads and checks the file
      range_sigma: 1.0
      acceleration_psd: 0.1
      initial_mean: [0, 0, 1, 0.5]
      initial_variances: [25, 25, 1, 1]
  filter:   { plugin: filter.ukf, params: { alpha: 1.0, kappa: 1.0 } }
  smoother: { plugin: smoother.urts }         # uses the filter's sigma-point rule
  counter:  { plugin: sink.template_counter }
  metrics:  { plugin: sink.summary_metrics }

  data_rb:
    plugin: source.csv_measurements
    params: { path: data/ranges.csv, measurement_columns: [r0, r1, r2, r3], column_ids: [0, 2, 4, 6],
              truth_columns: [p_x, p_y, v_x, v_y] }
  model_rb:
    plugin: model.range_bearing
    params:
      sensor_positions: { file: data/anchors.csv }
      range_sigma: 1.0
      acceleration_psd: 0.1
      initial_mean: [0, 0, 1, 0.5]
      initial_covariance: [25, 25, 1, 1]
  filter_rb: { plugin: filter.ukf, params: { alpha: 1.0, kappa: 1.0 } }

  # The anchor positions as per-measurement side data, joined by id from a table file.
  data_side:
    plugin: source.csv_measurements
    params:
      path: data/ranges.csv
      measurement_columns: [r0, r1, r2, r3]
      side_data: { file: data/anchor_table.csv, header_lines: 1 }
      side_data_columns: [id, a_x, a_y]
  model_side:
    plugin: model.template_ranges
    params: { range_sigma: 1.0, acceleration_psd: 0.1, initial_mean: [0, 0, 1, 0.5], initial_variances: [25, 25, 1, 1] }
  filter_side: { plugin: filter.ukf, params: { alpha: 1.0, kappa: 1.0 } }
edges:
  - data -> model -> filter -> smoother -> metrics
  - filter -> metrics
  - data -> counter
  - data_rb -> model_rb -> filter_rb -> metrics
  - data_side -> model_side -> filter_side -> metrics
experiment: { mode: single, seed: 1 }
outputs: { directory: results/template_ranges_example }
