// Discretisation of the INS error model over aiding intervals (see the header).
#include "estgraph/navigation/ins_error_discretization.hpp"

#include "estgraph/cpu_features.hpp"

#include <atomic>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/normal_gravity_grid.hpp"

namespace estgraph::navigation {
namespace {

constexpr double kTimeTolerance = 1e-6;  // s: epoch and IMU times closer than this coincide
void check_finite_sample(const NominalSample& sample, std::size_t j) {
  const NavigationState& s = sample.state;
  const bool finite = std::isfinite(s.time) && std::isfinite(s.latitude) &&
                      std::isfinite(s.longitude) && std::isfinite(s.height) && s.v_n.allFinite() &&
                      s.q_b_n.coeffs().allFinite() && sample.f_b.allFinite();
  if (!finite) {
    std::ostringstream message;
    message << "discretize_ins_error_model: nominal INS sample " << j << " (t = " << s.time
            << " s) has a non-finite entry";
    throw DataError(message.str());
  }
}

}  // namespace

namespace {

using Pattern = InsErrorDiscretization::Pattern;

// Rows of each column of M that can be non-zero (the first `columns`), and for F the same
// without the rows k whose column k is empty.
template <typename Matrix>
void make_pattern(const Matrix& M, int columns, Pattern& p) {
  for (int j = 0; j < columns; ++j) {
    int c = 0;
    for (int k = 0; k < 9; ++k)
      if (M(k, j) != 0.0) p.row[j][c++] = static_cast<unsigned char>(k);
    p.count[j] = static_cast<unsigned char>(c);
  }
  for (int j = columns; j < 9; ++j) p.count[j] = 0;
  for (int j = 0; j < 9; ++j) {
    int c = 0;
    for (int i = 0; i < p.count[j]; ++i)
      if (p.count[p.row[j][i]] > 0 || columns != 9) p.row_nonzero_columns[j][c++] = p.row[j][i];
    p.count_nonzero_columns[j] = static_cast<unsigned char>(c);
  }
}

// Where F = ins_error_dynamics(...) and B = ins_error_input(...) can be non-zero: their
// patterns at a generic point (no accidental zeros), and the positions outside them, which
// add_step() checks (an F with other non-zeros gets a pattern of its own).
struct ModelPatterns {
  Pattern F, B;
  int F_zero[81], F_zeros = 0;
  int B_zero[54], B_zeros = 0;
};

const ModelPatterns& model_patterns() {
  static const ModelPatterns patterns = [] {
    InsLinearizationPoint point;
    point.latitude = 0.7;
    point.height = 1234.0;
    point.v_eb_n = Eigen::Vector3d(101.0, -53.0, 7.0);
    const InsErrorMatrix F = ins_error_dynamics(point, Eigen::Vector3d(1.3, -0.4, -9.7));
    Eigen::Matrix3d C;
    C << 0.36, -0.48, 0.8, 0.8, 0.6, 0.1, -0.48, 0.64, 0.6;  // every entry non-zero
    const InsErrorInputMatrix B = ins_error_input(C);
    ModelPatterns p;
    make_pattern(F, 9, p.F);
    make_pattern(B, 6, p.B);
    for (int i = 0; i < 81; ++i)
      if (F.data()[i] == 0.0) p.F_zero[p.F_zeros++] = i;
    for (int i = 0; i < 54; ++i)
      if (B.data()[i] == 0.0) p.B_zero[p.B_zeros++] = i;
    return p;
  }();
  return patterns;
}

// True when every entry at `zeros` is zero.
bool zero_at(const double* data, const int* zeros, int count) {
  bool all = true;
  for (int i = 0; i < count; ++i) all &= data[zeros[i]] == 0.0;
  return all;
}

// ---- the backward accumulation of one interval ------------------------------------------
// Plain loops over arrays (column-major 9 x 9 / 9 x 6; W row-major with leading dimension
// `ld`), written so that the compiler vectorises them; compiled for the baseline instruction
// set and again for AVX2 (kernel_avx2). The two differ only in vector width: every sum is formed
// in the order written, and without FMA (the AVX2 target does not include it), so their results
// are identical bit for bit.

struct IntervalWork {
  double R[81], RF[81], RF2[81], RF3[81];
  double psi[9][9];
};

// out = X F over F's pattern (count/row); two accumulators per column.
inline __attribute__((always_inline)) void multiply_pattern(const double* X, const double* F,
                                                            const unsigned char* count,
                                                            const unsigned char (*row)[9], double* out) {
  for (int j = 0; j < 9; ++j) {
    const int n = count[j];
    const unsigned char* r = row[j];
    const double* f = F + 9 * j;
    double a[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    double b[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    int c = 0;
    for (; c + 1 < n; c += 2) {
      const double f0 = f[r[c]], f1 = f[r[c + 1]];
      const double* x0 = X + 9 * r[c];
      const double* x1 = X + 9 * r[c + 1];
      for (int i = 0; i < 9; ++i) {
        a[i] += x0[i] * f0;
        b[i] += x1[i] * f1;
      }
    }
    if (c < n) {
      const double f0 = f[r[c]];
      const double* x0 = X + 9 * r[c];
      for (int i = 0; i < 9; ++i) a[i] += x0[i] * f0;
    }
    for (int i = 0; i < 9; ++i) out[9 * j + i] = a[i] + b[i];
  }
}

// Σ_c a[c] b[c] with four partial sums (lanes), combined as (s0 + s1) + (s2 + s3).
inline __attribute__((always_inline)) double dot4(const double* a, const double* b, int n) {
  double s[4] = {0, 0, 0, 0};
  int c = 0;
  for (; c + 4 <= n; c += 4)
    for (int l = 0; l < 4; ++l) s[l] += a[c + l] * b[c + l];
  for (; c < n; ++c) s[0] += a[c] * b[c];
  return (s[0] + s[1]) + (s[2] + s[3]);
}

struct IntervalArguments {
  const InsErrorDiscretization::Step* steps;
  int n;
  const Pattern* model_F;
  const Pattern* model_B;
  double* W;  // 9 x ld, row-major
  long ld;
  double* transition;  // 81
  double* bias_input;  // 54
  double* noise;       // 81
};

inline __attribute__((always_inline)) void accumulate_interval(const IntervalArguments& in) {
  IntervalWork w;
  for (int i = 0; i < 81; ++i) w.R[i] = (i % 10 == 0) ? 1.0 : 0.0;
  for (int i = 0; i < 54; ++i) in.bias_input[i] = 0.0;
  for (int s = in.n - 1; s >= 0; --s) {
    const InsErrorDiscretization::Step& step = in.steps[s];
    const Pattern& Fp = step.model_F ? *in.model_F : step.own_F;
    const Pattern& Bp = step.model_B ? *in.model_B : step.own_B;
    const double* F = step.F.data();
    const double* B = step.B.data();
    const double dt = step.dt;
    const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt;
    // R Φ_i = R + dt RF + dt²/2 RF² + dt³/6 RF³,  R Ψ_i = dt R + dt²/2 RF + dt³/6 RF² + dt⁴/24 RF³.
    const double phi1 = dt, phi2 = dt2 / 2.0, phi3 = dt3 / 6.0;
    const double psi0 = dt, psi1 = dt2 / 2.0, psi2 = dt3 / 6.0, psi3 = dt4 / 24.0;
    multiply_pattern(w.R, F, Fp.count, Fp.row, w.RF);
    multiply_pattern(w.RF, F, Fp.count_nonzero_columns, Fp.row_nonzero_columns, w.RF2);
    multiply_pattern(w.RF2, F, Fp.count_nonzero_columns, Fp.row_nonzero_columns, w.RF3);
    bool needed[9] = {false, false, false, false, false, false, false, false, false};
    for (int j = 0; j < 6; ++j)
      for (int c = 0; c < Bp.count[j]; ++c) needed[Bp.row[j][c]] = true;
    for (int k = 0; k < 9; ++k) {
      double* r = w.R + 9 * k;
      const double* a = w.RF + 9 * k;
      const double* b = w.RF2 + 9 * k;
      const double* c = w.RF3 + 9 * k;
      if (Fp.count[k] == 0) {
        if (needed[k])
          for (int i = 0; i < 9; ++i) w.psi[k][i] = r[i] * psi0;
        continue;
      }
      if (needed[k])
        for (int i = 0; i < 9; ++i) w.psi[k][i] = ((r[i] * psi0 + a[i] * psi1) + b[i] * psi2) + c[i] * psi3;
      for (int i = 0; i < 9; ++i) r[i] += (a[i] * phi1 + b[i] * phi2) + c[i] * phi3;
    }
    // G_i = R Ψ_i B: into C and, scaled by S^{1/2}, into W's columns 6s..6s+5.
    for (int j = 0; j < 6; ++j) {
      double g[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      for (int c = 0; c < Bp.count[j]; ++c) {
        const int k = Bp.row[j][c];
        const double bkj = B[9 * j + k];
        for (int i = 0; i < 9; ++i) g[i] += w.psi[k][i] * bkj;
      }
      const double sigma = step.noise_sigma(j);
      double* column = in.bias_input + 9 * j;
      for (int i = 0; i < 9; ++i) {
        column[i] += g[i];
        in.W[i * in.ld + 6 * s + j] = g[i] * sigma;
      }
    }
  }
  for (int i = 0; i < 81; ++i) in.transition[i] = w.R[i];
  // Q = W Wᵀ: the lower triangle's dot products of W's rows, mirrored (exactly symmetric).
  const int m = 6 * in.n;
  for (int a = 0; a < 9; ++a) {
    for (int b = 0; b <= a; ++b) {
      const double q = dot4(in.W + a * in.ld, in.W + b * in.ld, m);
      in.noise[9 * b + a] = q;
      in.noise[9 * a + b] = q;
    }
  }
}

void kernel_baseline(const IntervalArguments& in) { accumulate_interval(in); }

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define ESTGRAPH_DISCRETIZATION_AVX2 1
__attribute__((target("avx2"))) void kernel_avx2(const IntervalArguments& in) { accumulate_interval(in); }
#endif

bool cpu_has_avx2() {
#ifdef ESTGRAPH_DISCRETIZATION_AVX2
  return cpu_supports_avx2();
#else
  return false;
#endif
}

std::atomic<bool>& use_avx2() {
  static std::atomic<bool> use{cpu_has_avx2()};
  return use;
}

}  // namespace

bool discretization_avx2_available() { return cpu_has_avx2(); }

bool set_discretization_avx2(bool enabled) { return use_avx2().exchange(enabled && cpu_has_avx2()); }

void InsErrorDiscretization::reset() {
  steps_used_ = 0;
  transition_.setIdentity();
  bias_input_.setZero();
  noise_covariance_.setZero();
  finished_ = true;
}

InsErrorDiscretization::Step& InsErrorDiscretization::next_step(const Eigen::Matrix<double, 6, 1>& noise_variance,
                                                                double dt) {
  if (static_cast<int>(steps_.size()) <= steps_used_) {
    steps_.emplace_back();
    steps_.back().B.setZero();
  }
  Step& step = steps_[static_cast<std::size_t>(steps_used_++)];
  if (noise_variance != last_variance_) {
    last_variance_ = noise_variance;
    last_sigma_ = noise_variance.cwiseSqrt();
  }
  step.noise_sigma = last_sigma_;
  step.dt = dt;
  finished_ = false;
  return step;
}

void InsErrorDiscretization::add_step(const InsErrorMatrix& F, const InsErrorInputMatrix& B,
                                      double dt, const Eigen::Matrix<double, 6, 1>& noise_variance) {
  Step& step = next_step(noise_variance, dt);
  const ModelPatterns& patterns = model_patterns();
  step.F = F;
  step.B = B;
  step.model_F = zero_at(F.data(), patterns.F_zero, patterns.F_zeros);
  if (!step.model_F) make_pattern(F, 9, step.own_F);
  step.model_B = zero_at(B.data(), patterns.B_zero, patterns.B_zeros);
  if (!step.model_B) make_pattern(B, 6, step.own_B);
}

void InsErrorDiscretization::add_model_step(const InsErrorMatrix& F_start, const InsErrorMatrix& F_end,
                                            const Eigen::Matrix3d& C_start, const Eigen::Matrix3d& C_end, double dt,
                                            const Eigen::Matrix<double, 6, 1>& noise_variance) {
  Step& step = next_step(noise_variance, dt);
  step.F = 0.5 * (F_start + F_end);
  // ins_error_input(C̄): only its two blocks are written; a step's B is zero elsewhere (set
  // when the step's storage was created, or left by add_step with the model's pattern).
  if (!step.model_B) step.B.setZero();
  const Eigen::Matrix3d C = 0.5 * (C_start + C_end);
  step.B.block<3, 3>(InsErrorIndex::velocity, 0) = C;
  step.B.block<3, 3>(InsErrorIndex::attitude, 3) = C;
  step.model_F = true;
  step.model_B = true;
}

void InsErrorDiscretization::finish() const {
  // Φ_i = exp(F dt) and ∫_0^dt exp(F s) ds by Taylor series to third order in F dt: |F dt| is
  // at most ~0.1 (the specific-force block at 100 Hz), which enters only through products with
  // the much smaller Earth-rate/Schuler blocks, so the truncation is far below 1e-9.
  const int n = steps_used_;
  if (n == 0) {
    transition_.setIdentity();
    bias_input_.setZero();
    noise_covariance_.setZero();
    finished_ = true;
    return;
  }
  if (stacked_.cols() < 6 * n) stacked_.resize(9, 6 * n);
  const ModelPatterns& patterns = model_patterns();
  IntervalArguments arguments{steps_.data(), n, &patterns.F, &patterns.B, stacked_.data(),
                              static_cast<long>(stacked_.cols()), transition_.data(), bias_input_.data(),
                              noise_covariance_.data()};
#ifdef ESTGRAPH_DISCRETIZATION_AVX2
  if (use_avx2().load(std::memory_order_relaxed)) {
    kernel_avx2(arguments);
  } else {
    kernel_baseline(arguments);
  }
#else
  kernel_baseline(arguments);
#endif
  finished_ = true;
}

std::vector<DiscreteInsErrorModel> discretize_ins_error_model(
    const std::vector<NominalSample>& nominal, const std::vector<double>& epoch_times,
    const ImuWhiteNoise& noise, const EarthModel& earth) {
  std::vector<DiscreteInsErrorModel> models;
  InsErrorModelDiscretizer(earth).run(nominal, epoch_times, noise, models);
  return models;
}

void InsErrorModelDiscretizer::run(const std::vector<NominalSample>& nominal, const std::vector<double>& epoch_times,
                                   const ImuWhiteNoise& noise, std::vector<DiscreteInsErrorModel>& models) {
  const EarthModel& earth = earth_;
  if (nominal.size() < 2) {
    throw DataError("discretize_ins_error_model: the nominal INS trajectory needs at least 2 "
                    "samples, got " + std::to_string(nominal.size()));
  }
  if (epoch_times.size() < 2) {
    throw DataError("discretize_ins_error_model: need t_0 and at least one epoch, got " +
                    std::to_string(epoch_times.size()) + " epoch times");
  }
  if (!(noise.accelerometer_sigma >= 0.0) || !(noise.gyro_sigma >= 0.0)) {
    throw DataError("discretize_ins_error_model: IMU noise sigmas must be >= 0");
  }
  for (std::size_t j = 0; j < nominal.size(); ++j) {
    check_finite_sample(nominal[j], j);
    if (j > 0 && !(nominal[j].state.time > nominal[j - 1].state.time)) {
      std::ostringstream message;
      message << "discretize_ins_error_model: nominal INS times must increase strictly; sample "
              << j << " has t = " << nominal[j].state.time << " s after t = "
              << nominal[j - 1].state.time << " s";
      throw DataError(message.str());
    }
  }
  for (std::size_t k = 0; k < epoch_times.size(); ++k) {
    if (!std::isfinite(epoch_times[k]) || (k > 0 && !(epoch_times[k] > epoch_times[k - 1]))) {
      std::ostringstream message;
      message << "discretize_ins_error_model: epoch times must be finite and increase strictly; "
              << "epoch " << k << " has t = " << epoch_times[k] << " s";
      throw DataError(message.str());
    }
  }
  const double first = nominal.front().state.time;
  const double last = nominal.back().state.time;
  if (epoch_times.front() < first - kTimeTolerance || epoch_times.back() > last + kTimeTolerance) {
    std::ostringstream message;
    message.precision(12);
    message << "discretize_ins_error_model: epochs span [" << epoch_times.front() << ", "
            << epoch_times.back() << "] s but the INS trajectory covers only [" << first << ", "
            << last << "] s";
    throw DataError(message.str());
  }

  Eigen::Matrix<double, 6, 1> noise_variance;
  noise_variance.head<3>().setConstant(noise.accelerometer_sigma * noise.accelerometer_sigma);
  noise_variance.tail<3>().setConstant(noise.gyro_sigma * noise.gyro_sigma);

  const int T = static_cast<int>(epoch_times.size()) - 1;
  models.resize(static_cast<std::size_t>(T));
  InsErrorDiscretization& discretization = discretization_;
  discretization.reset();
  NormalGravityGrid gravity(earth);

  // F and C_b_n at one nominal sample, with that sample's own specific force; the gravity
  // partials from the grid interpolant (no GeographicLib call per sample).
  auto dynamics_at = [&](std::size_t i, InsErrorMatrix& F, Eigen::Matrix3d& C_b_n) {
    const NavigationState& state = nominal[i].state;
    InsLinearizationPoint point;
    point.latitude = state.latitude;
    point.height = state.height;
    point.v_eb_n = state.v_n;
    Eigen::Vector3d g_n;
    Eigen::Matrix3d gravity_gradient;
    gravity.gravity_n(state.latitude, state.height, g_n, gravity_gradient);
    ins_error_dynamics_without_specific_force(point, gravity_gradient, F, earth);
    C_b_n = state.C_b_n();
    set_specific_force_coupling(C_b_n * nominal[i].f_b, F);
  };

  // First IMU step that ends after t_0.
  std::size_t j = 0;
  while (j + 1 < nominal.size() && nominal[j + 1].state.time <= epoch_times[0] + kTimeTolerance) ++j;

  InsErrorMatrix F_start, F_end;
  Eigen::Matrix3d C_start, C_end;
  dynamics_at(j, F_start, C_start);

  int k = 1;
  double segment_start = epoch_times[0];
  for (; j + 1 < nominal.size() && k <= T; ++j) {
    const NavigationState& a = nominal[j].state;
    const NavigationState& b = nominal[j + 1].state;
    dynamics_at(j + 1, F_end, C_end);
    // Trapezoidal: F and B held at the mean of the step's end points (add_model_step).

    while (k <= T && epoch_times[static_cast<std::size_t>(k)] <= b.time + kTimeTolerance) {
      const double epoch_time = epoch_times[static_cast<std::size_t>(k)];
      const double end = std::abs(epoch_time - b.time) <= kTimeTolerance ? b.time : epoch_time;
      const double dt = end - std::max(segment_start, a.time);
      if (dt > kTimeTolerance) discretization.add_model_step(F_start, F_end, C_start, C_end, dt, noise_variance);
      DiscreteInsErrorModel& model = models[static_cast<std::size_t>(k - 1)];
      model.transition = discretization.transition();
      model.bias_input = discretization.bias_input();
      model.noise_covariance = discretization.noise_covariance();
      const double alpha = (end - a.time) / (b.time - a.time);
      model.ins_position.latitude = a.latitude + alpha * (b.latitude - a.latitude);
      model.ins_position.longitude = a.longitude + alpha * (b.longitude - a.longitude);
      model.ins_position.height = a.height + alpha * (b.height - a.height);
      discretization.reset();
      segment_start = end;
      ++k;
    }
    if (k <= T) {
      const double dt = b.time - std::max(segment_start, a.time);
      if (dt > kTimeTolerance) discretization.add_model_step(F_start, F_end, C_start, C_end, dt, noise_variance);
      segment_start = b.time;
    }
    F_start = F_end;
    C_start = C_end;
  }
  if (k <= T) {
    std::ostringstream message;
    message.precision(12);
    message << "discretize_ins_error_model: epoch " << k << " at t = "
            << epoch_times[static_cast<std::size_t>(k)] << " s lies after the last INS sample (t = "
            << last << " s)";
    throw DataError(message.str());
  }
}

}  // namespace estgraph::navigation
