// model.tight_ins_gps as a Relinearization (estgraph/model.hpp) on takeoff-510:
//  - relinearize(Θ_ref) on a model bound at 0 gives, bit for bit, what a fresh bind() with
//    nominal_bias = Θ_ref gives: A_t, C_t, u_t, Q_t, R_t, the measurement function, the INS
//    solution and the true states; Θ is untouched; back to 0 reproduces the first binding;
//  - linearised at the truth, the model reproduces the INS error far better than at 0;
//  - wrong size → ConfigError, non-finite → NumericalError, unbound → DataError, an INS that
//    leaves the Earth → NumericalError with the previous linearisation kept;
//  - relinearize() allocates nothing after its first call, also when the linearisation is not
//    in the cache (malloc is interposed in this executable, as in
//    tests/filters/test_filter_allocations.cpp, and counted only while `counting` is set);
//  - the process's InsLinearizationCache: a second model bound to the same data at the same
//    point is served from it, bit for bit what an uncached bind computes; its entries die with
//    their data set. The comparisons with "a fresh bind" run with the cache disabled, so that
//    they compare two computations, not one object with itself.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "estgraph/error.hpp"
#include "estgraph/navigation/ins_linearization_cache.hpp"
#include "takeoff_scenario.hpp"
#include "tight_ins_gps_model.hpp"

#include "../support/allocation_counter.hpp"

using allocation_counter::allocations;
using allocation_counter::counting;

namespace {

using estgraph::DataSetPtr;
using estgraph::Value;
using estgraph::plugins::TightInsGpsModel;
using estgraph::testing::make_parameters;
using estgraph::testing::ScenarioData;

const std::string kScenario = std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/takeoff-510.yaml";

DataSetPtr data_set() {
  static const ScenarioData scenario(kScenario);
  static const DataSetPtr data = scenario.generate(510);
  return data;
}

Eigen::VectorXd true_theta() { return *data_set()->true_parameters; }

// A second linearisation point, away from 0 and from the truth, with mixed signs.
Eigen::VectorXd other_theta() {
  Eigen::VectorXd theta(6);
  theta << -0.03, 0.08, 0.02, 3e-5, -7e-5, 1e-4;
  return theta;
}

using estgraph::navigation::InsLinearizationCache;

// Sets the process cache's capacity for one scope (0: every linearisation is computed).
class CacheCapacity {
 public:
  explicit CacheCapacity(std::size_t capacity) : saved_(InsLinearizationCache::instance().capacity()) {
    InsLinearizationCache::instance().clear();
    InsLinearizationCache::instance().set_capacity(capacity);
  }
  ~CacheCapacity() {
    InsLinearizationCache::instance().clear();
    InsLinearizationCache::instance().set_capacity(saved_);
  }

 private:
  std::size_t saved_;
};

std::unique_ptr<TightInsGpsModel> make_model(const std::map<std::string, Value>& given = {}) {
  return std::make_unique<TightInsGpsModel>(make_parameters(TightInsGpsModel::manifest(), "model", given));
}

// Everything of a bound model that depends on the linearisation point (and the rest).
struct Snapshot {
  std::vector<Eigen::MatrixXd> A, C, Q, R, y;
  std::vector<Eigen::VectorXd> u, offset;
  std::vector<estgraph::navigation::NavigationState> ins;
  Eigen::MatrixXd truth;
  Eigen::VectorXd m0;
  Eigen::MatrixXd P0;
};

// A batch of states around the true error at t (5 columns: the truth and ±1 km / ±30 m/s
// perturbations), for measure() and propagate().
Eigen::MatrixXd batch(const TightInsGpsModel& model, int t) {
  const Eigen::MatrixXd truth = *model.true_states();
  Eigen::MatrixXd x = truth.col(t).replicate(1, 5);
  x(6, 1) += 1.5e-4;
  x(7, 2) -= 1.5e-4;
  x(8, 3) += 1000.0;
  x(0, 4) += 30.0;
  x(9, 4) += 500.0;
  return x;
}

Snapshot snapshot(const TightInsGpsModel& model) {
  Snapshot s;
  const int T = model.epoch_count();
  for (int t = 1; t <= T; ++t) {
    s.A.push_back(model.transition_matrix(t));
    s.C.push_back(model.parameter_matrix(t));
    s.u.push_back(model.known_input(t));
    s.Q.push_back(model.process_noise(t));
    s.R.push_back(model.measurement_noise(t));
    const Eigen::MatrixXd x = batch(model, t);
    Eigen::MatrixXd y(model.measurement_dimension(t), x.cols());
    model.measure(t, x, y);
    s.y.push_back(y);
    Eigen::MatrixXd next(11, 1);
    model.propagate(t, Eigen::MatrixXd::Zero(11, 1), next);
    s.offset.push_back(next.col(0));
  }
  s.ins = model.ins_solution();
  s.truth = *model.true_states();
  s.m0 = model.initial_mean();
  s.P0 = model.initial_covariance();
  return s;
}

bool same_state(const estgraph::navigation::NavigationState& a, const estgraph::navigation::NavigationState& b) {
  return a.time == b.time && a.latitude == b.latitude && a.longitude == b.longitude && a.height == b.height &&
         a.v_n == b.v_n && a.q_b_n.coeffs() == b.q_b_n.coeffs();
}

// Bit-for-bit comparison; on failure prints the first difference and its size.
void expect_identical(const Snapshot& a, const Snapshot& b, const std::string& label) {
  ASSERT_EQ(a.A.size(), b.A.size()) << label;
  int failures = 0;
  auto check = [&](const char* what, std::size_t t, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    if (x.rows() == y.rows() && x.cols() == y.cols() && x == y) return;
    if (++failures > 5) return;
    ADD_FAILURE() << label << ": " << what << " differs at epoch " << t + 1 << ", max |difference| "
                  << (x.rows() == y.rows() && x.cols() == y.cols() ? (x - y).cwiseAbs().maxCoeff() : -1.0);
  };
  for (std::size_t t = 0; t < a.A.size(); ++t) {
    check("A_t", t, a.A[t], b.A[t]);
    check("C_t", t, a.C[t], b.C[t]);
    check("u_t", t, a.u[t], b.u[t]);
    check("Q_t", t, a.Q[t], b.Q[t]);
    check("R_t", t, a.R[t], b.R[t]);
    check("h_t(x)", t, a.y[t], b.y[t]);
    check("u_t - C_t Theta", t, a.offset[t], b.offset[t]);
  }
  ASSERT_EQ(a.ins.size(), b.ins.size());
  for (std::size_t t = 0; t < a.ins.size(); ++t)
    if (!same_state(a.ins[t], b.ins[t])) {
      ADD_FAILURE() << label << ": ins_solution() differs at epoch " << t;
      break;
    }
  EXPECT_TRUE(a.truth == b.truth) << label << ": true_states() differ by " << (a.truth - b.truth).cwiseAbs().maxCoeff();
  EXPECT_TRUE(a.m0 == b.m0 && a.P0 == b.P0) << label << ": prior differs";
}

}  // namespace

TEST(TightInsGpsRelinearization, EqualsAFreshBindAtTheNewPoint) {
  const CacheCapacity uncached(0);
  const DataSetPtr data = data_set();
  const Eigen::VectorXd theta = true_theta() * 2.0;  // Θ, distinct from every Θ_ref below
  auto model = make_model({{"initial_parameters", Value::from_vector(theta)}});
  model->bind(data);
  ASSERT_NE(model->relinearization(), nullptr);
  EXPECT_TRUE(model->linearization_point().isZero(0.0));
  for (const Eigen::VectorXd& reference : {true_theta(), other_theta()}) {
    model->relinearization()->relinearize(reference);
    EXPECT_TRUE(model->linearization_point() == reference);
    EXPECT_TRUE(model->parameters() == theta) << "relinearize must not change Theta";
    auto fresh = make_model({{"initial_parameters", Value::from_vector(theta)},
                             {"nominal_bias", Value::from_vector(reference)}});
    fresh->bind(data);
    EXPECT_TRUE(fresh->linearization_point() == reference);
    expect_identical(snapshot(*model), snapshot(*fresh), "Theta_ref = " + std::to_string(reference(0)));
    // u_t = C_t Θ_ref.
    EXPECT_TRUE(model->known_input(200).isApprox(model->parameter_matrix(200) * reference, 1e-15));
  }
}

TEST(TightInsGpsRelinearization, BackToZeroReproducesTheFirstBinding) {
  const CacheCapacity uncached(0);
  const DataSetPtr data = data_set();
  auto model = make_model({{"initial_parameters", Value::from_vector(true_theta())}});
  model->bind(data);
  const Snapshot first = snapshot(*model);
  model->relinearize(other_theta());
  model->relinearize(true_theta());
  model->relinearize(Eigen::VectorXd::Zero(6));
  expect_identical(snapshot(*model), first, "back to 0");
}

TEST(TightInsGpsRelinearization, AtTheEstimateTheOffsetIsExactlyZero) {
  const DataSetPtr data = data_set();
  auto model = make_model({{"initial_parameters", Value::from_vector(other_theta())}});
  model->bind(data);
  model->relinearize(model->parameters());
  Eigen::MatrixXd next(11, 1);
  for (int t = 1; t <= model->epoch_count(); ++t) {
    model->propagate(t, Eigen::MatrixXd::Zero(11, 1), next);
    ASSERT_TRUE(next.isZero(0.0)) << "epoch " << t << ": u_t - C_t Theta = " << next.transpose();
  }
}

TEST(TightInsGpsRelinearization, LinearisedAtTheTruthTheModelFollowsTheInsError) {
  // Eq. (1) without noise from the true initial error, Θ = truth: the relative error of the
  // propagated position against the actual true − INS, linearised at 0 and at the truth.
  const DataSetPtr data = data_set();
  auto model = make_model({{"initial_parameters", Value::from_vector(true_theta())}});
  model->bind(data);
  auto run = [&]() {
    const Eigen::MatrixXd truth = *model->true_states();
    Eigen::MatrixXd x = truth.col(0), next(11, 1);
    double worst = 0.0;
    for (int t = 1; t <= model->epoch_count(); ++t) {
      model->propagate(t, x, next);
      x = next;
      worst = std::max(worst, std::abs(x(8, 0) - truth(8, t)));  // height error, m
    }
    return worst;
  };
  const double at_zero = run();
  model->relinearize(true_theta());
  const double at_truth = run();
  std::printf("max |model - actual| height error over 510 s: linearised at 0: %.3f m, at the truth: %.3g m\n",
              at_zero, at_truth);
  // At the truth what is left is the part of the error driven by the IMU noise (the model is
  // propagated without noise): 1.3 m against 84 m from the linearisation at 0.
  EXPECT_LT(at_truth, 0.05 * at_zero);
}

TEST(TightInsGpsRelinearization, BadInputGivesClearErrors) {
  const DataSetPtr data = data_set();
  auto unbound = make_model();
  EXPECT_THROW(unbound->relinearize(Eigen::VectorXd::Zero(6)), estgraph::DataError);

  auto model = make_model();
  model->bind(data);
  try {
    model->relinearize(Eigen::VectorXd::Zero(5));
    ADD_FAILURE() << "a Theta_ref of size 5 must fail";
  } catch (const estgraph::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("node 'model'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("6 entries"), std::string::npos) << e.what();
  }
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(6);
  nan(4) = std::nan("");
  try {
    model->relinearize(nan);
    ADD_FAILURE() << "a non-finite Theta_ref must fail";
  } catch (const estgraph::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("node 'model'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
  // A (finite) accelerometer bias of 1e300 m/s^2 drives the INS off the Earth at the first
  // step: the mechanization fails and the model keeps its linearisation.
  model->relinearize(true_theta());
  const Snapshot before = snapshot(*model);
  Eigen::VectorXd absurd = Eigen::VectorXd::Zero(6);
  absurd(0) = 1e300;
  try {
    model->relinearize(absurd);
    ADD_FAILURE() << "an INS driven off the Earth must fail";
  } catch (const estgraph::NumericalError& e) {
    std::printf("relinearize(1e300, 0, ...): %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("node 'model'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("strapdown mechanization"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(model->linearization_point() == true_theta());
  expect_identical(snapshot(*model), before, "after a failed relinearize");
}

TEST(TightInsGpsRelinearization, AllocatesNothingAfterTheFirstCall) {
  // Capacity 2: from the third point on every relinearisation is a miss that refills the
  // storage of the least recently used entry (the model holds only its current one).
  const CacheCapacity small(2);
  const DataSetPtr data = data_set();
  auto model = make_model();
  model->bind(data);
  model->relinearize(true_theta());  // sizes every buffer (none should be left to size)
  for (int k = 1; k <= 4; ++k) {
    const Eigen::VectorXd reference = other_theta() * (1.0 + 0.1 * k);
    allocations = 0;
    counting = true;
    model->relinearize(reference);
    counting = false;
    EXPECT_EQ(allocations.load(), 0) << "point " << k;
  }
  EXPECT_EQ(InsLinearizationCache::instance().statistics().hits, 0u);
  // A hit (point 3, still cached) allocates nothing either.
  const Eigen::VectorXd cached_point = other_theta() * (1.0 + 0.1 * 3);
  allocations = 0;
  counting = true;
  model->relinearize(cached_point);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(InsLinearizationCache::instance().statistics().hits, 1u);
  // The interposition works: a copy of the INS solution allocates.
  allocations = 0;
  counting = true;
  const auto copy = model->ins_solution();
  counting = false;
  EXPECT_GE(allocations.load(), 1);
  EXPECT_EQ(copy.size(), 511u);
}

TEST(TightInsGpsRelinearization, CachedLinearisationEqualsAComputedOne) {
  const DataSetPtr data = data_set();
  Snapshot computed;
  {
    const CacheCapacity uncached(0);
    auto model = make_model({{"nominal_bias", Value::from_vector(other_theta())}});
    model->bind(data);
    computed = snapshot(*model);
  }
  const CacheCapacity cached(16);
  auto first = make_model({{"nominal_bias", Value::from_vector(other_theta())}});
  first->bind(data);
  auto second = make_model({{"nominal_bias", Value::from_vector(other_theta())}});
  second->bind(data);  // the same data and point: served from the cache
  const InsLinearizationCache::Statistics statistics = InsLinearizationCache::instance().statistics();
  EXPECT_EQ(statistics.misses, 1u);
  EXPECT_EQ(statistics.hits, 1u);
  expect_identical(snapshot(*second), computed, "served from the cache");
  // Relinearised at a cached point (first's), and back: hits, the same matrices.
  auto third = make_model();
  third->bind(data);
  third->relinearize(other_theta());
  expect_identical(snapshot(*third), computed, "relinearised onto a cached point");
  EXPECT_EQ(InsLinearizationCache::instance().statistics().hits, 2u);
  // Different IMU noise levels are a different linearisation (Q_t).
  auto noisier = make_model({{"nominal_bias", Value::from_vector(other_theta())},
                             {"gyro_noise", Value::real(1e-3)}});
  noisier->bind(data);
  EXPECT_EQ(InsLinearizationCache::instance().statistics().misses, 3u);
  EXPECT_FALSE(noisier->process_noise(100) == second->process_noise(100));
}

TEST(TightInsGpsRelinearization, CacheEntriesDieWithTheirDataSet) {
  const CacheCapacity cached(16);
  const ScenarioData scenario(kScenario);
  {
    const DataSetPtr run_data = scenario.generate(60);
    auto model = make_model();
    model->bind(run_data);
    model->relinearize(true_theta());
    auto again = make_model();
    again->bind(run_data);
    EXPECT_EQ(InsLinearizationCache::instance().statistics().hits, 1u);
    EXPECT_EQ(InsLinearizationCache::instance().size(), 2u);
  }
  // The models (and with them the data set) are gone: their entries no longer count, and a
  // data set made anew with the same contents is another data set (a miss, not a stale hit).
  EXPECT_EQ(InsLinearizationCache::instance().size(), 0u);
  const DataSetPtr remade = scenario.generate(60);
  auto fresh = make_model();
  fresh->bind(remade);
  EXPECT_EQ(InsLinearizationCache::instance().statistics().misses, 3u);
  EXPECT_EQ(InsLinearizationCache::instance().size(), 1u);
}
