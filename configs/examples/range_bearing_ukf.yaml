estgraph: 1
name: range_bearing_ukf
description: >
  Unscented Kalman filter + unscented RTS smoother on the standard nonlinear tracking
  benchmark: a manoeuvring 2D constant-velocity target (state: x, y positions and velocities;
  white-noise acceleration of spectral density 10 m^2/s^3) about 1.4 km from a fixed sensor at
  the origin that measures range (sigma 1 m) and bearing (sigma 1 mrad) once per second. The
  same model generates the data (node truth) and defines the estimator (node model), so a
  consistent filter has time-averaged NEES near 4 and NIS near 2.
  To compare with the extended Kalman filter, change the one word filter.ukf below to
  filter.ekf (no rebuild; the smoother recomputes its predictions from any filter's output).

# Why these numbers: the chi-square band of the time-averaged NEES, chi2(N T n)/(N T), treats
# the N x T values as independent. Estimation errors are correlated in time, which widens the
# real spread of the average by a factor sqrt(sum of the NEES autocorrelations). With a precise
# sensor and an agile target the filter forgets within a few epochs and that factor is 1.18
# (measured over 4000 runs); with the textbook sigma 5 m / 5 mrad, q = 0.1 m^2/s^3 it is 2.5
# and even a perfectly consistent filter would leave the band in almost half the campaigns.
# See docs/filters.md, "Consistency".

# The system, written once and used twice (YAML anchor/alias):
#   x_t = A(dt) x_{t-1} + w_t,  Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]] per axis, q = 10 m^2/s^3
#   y_t = [range, bearing] from the sensor + v_t; bearing residuals wrapped to (-pi, pi].
nodes:
  truth:
    plugin: model.range_bearing
    params: &tracker
      sensor_positions: [[0, 0]]
      range_sigma: 1.0
      bearing_sigma: 0.001
      acceleration_psd: 10.0
      initial_mean: [1000, 1000, 10, -5]
      initial_covariance: [100, 100, 10, 10]
  data:     { plugin: source.model_simulation, params: { epochs: 100, time_step: 1.0 } }
  model:    { plugin: model.range_bearing, params: *tracker }
  filter:   { plugin: filter.ukf }
  smoother: { plugin: smoother.urts }
  csv:      { plugin: sink.estimates_csv }
  metrics:  { plugin: sink.summary_metrics }
  consistency: { plugin: sink.consistency }   # NEES/NIS chi-square tests over the campaign

edges:
  - truth -> data -> model -> filter -> smoother -> csv
  - filter -> csv
  - filter -> metrics
  - smoother -> metrics
  - filter -> consistency
  - smoother -> consistency

experiment:
  mode: monte_carlo
  runs: 100
  seed: 20260101
  threads: 0

outputs:
  directory: results/range_bearing_ukf
