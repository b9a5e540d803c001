// "Hot paths allocate nothing": after a first pass (which sizes every buffer), filter.ukf,
// filter.ekf and smoother.urts run again over the same model — as in an EM loop — without a
// single heap allocation, whatever T, with varying measurement sets, empty epochs, sigma-point
// or exact linear prediction and numerical Jacobians. malloc is interposed in this executable
// (glibc: the executable's definition wins for every shared library too) and counted only
// while `counting` is set.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "../../plugins/filter/ekf/extended_kalman_filter.hpp"
#include "../../plugins/filter/ukf/unscented_kalman_filter.hpp"
#include "../../plugins/smoother/rts/rts_smoother.hpp"
#include "../../plugins/smoother/urts/unscented_rts_smoother.hpp"
#include "estgraph/estimation/innovation_sensitivity.hpp"
#include "range_bearing_fixture.hpp"

#include "../support/allocation_counter.hpp"

using allocation_counter::allocations;
using allocation_counter::counting;

using namespace filter_test;

namespace {

/// Allocations of the second filter (+ smoother) pass.
long second_pass(const estgraph::Model& model, estgraph::Filter& filter,
                 estgraph::Smoother* smoother, bool record_cross_covariance = false) {
  estgraph::NullReporter reporter;
  estgraph::RunContext ctx = context(reporter, "test");
  estgraph::FilterResult filtered;
  filtered.record_measurement_cross_covariance = record_cross_covariance;
  estgraph::SmootherResult smoothed;
  filter.run(model, ctx, filtered);
  if (smoother) smoother->run(model, filtered, ctx, smoothed);
  const double first = filtered.log_likelihood;
  allocations = 0;
  counting = true;
  filter.run(model, ctx, filtered);
  if (smoother) smoother->run(model, filtered, ctx, smoothed);
  counting = false;
  EXPECT_EQ(filtered.log_likelihood, first);  // the same pass, bit for bit
  return allocations.load();
}

}  // namespace

TEST(FilterAllocations, InterpositionCountsAllocations) {
  allocations = 0;
  counting = true;
  auto* M = new Eigen::MatrixXd(40, 40);
  counting = false;
  delete M;
  EXPECT_GE(allocations.load(), 1);
}

TEST(FilterAllocations, SecondPassesAllocateNothing) {
  using estgraph::plugins::ExtendedKalmanFilter;
  using estgraph::plugins::RtsSmoother;
  using estgraph::plugins::UnscentedKalmanFilter;
  using estgraph::plugins::UnscentedRauchTungStriebelSmoother;
  for (int T : {100, 1000}) {
    // Varying measurement sets and empty epochs; two sensors (m_t from 0 to 4).
    Eigen::MatrixXd sensors(2, 2);
    sensors << 0, 0, 2000, 0;
    auto model = simulated_range_bearing(
        T, 3, {{"sensor_positions", matrix(sensors)},
               {"observed_ids", id_lists({{0, 1, 2, 3}, {0}, {}, {3, 1}, {2}})}});
    for (const char* prediction : {"auto", "off"})
      for (const char* rule : {"scaled", "julier", "cubature"}) {
        auto ukf = make<UnscentedKalmanFilter>(
            {{"linear_prediction", text(prediction)}, {"sigma_points", text(rule)}});
        auto urts = make<UnscentedRauchTungStriebelSmoother>(
            {{"linear_prediction", text(prediction)}, {"sigma_points", text(rule)}});
        EXPECT_EQ(second_pass(*model, *ukf, urts.get()), 0) << T << " " << prediction << " " << rule;
      }
    for (const char* jacobians : {"auto", "numerical"}) {
      auto ekf = make<ExtendedKalmanFilter>({{"jacobians", text(jacobians)}});
      auto rts = make<RtsSmoother>();
      EXPECT_EQ(second_pass(*model, *ekf, rts.get()), 0) << T << " " << jacobians;
      auto urts = make<UnscentedRauchTungStriebelSmoother>({{"linear_prediction", text("off")}});
      EXPECT_EQ(second_pass(*model, *ekf, urts.get()), 0) << T << " " << jacobians;
    }
  }
}

TEST(FilterAllocations, SecondPassesRecordingCrossCovarianceAllocateNothing) {
  using estgraph::plugins::ExtendedKalmanFilter;
  using estgraph::plugins::UnscentedKalmanFilter;
  Eigen::MatrixXd sensors(2, 2);
  sensors << 0, 0, 2000, 0;
  auto model = simulated_range_bearing(
      300, 3, {{"sensor_positions", matrix(sensors)},
               {"observed_ids", id_lists({{0, 1, 2, 3}, {0}, {}, {3, 1}, {2}})}});
  for (const char* prediction : {"auto", "off"})
    for (const char* rule : {"scaled", "cubature"}) {
      auto ukf = make<UnscentedKalmanFilter>(
          {{"linear_prediction", text(prediction)}, {"sigma_points", text(rule)}});
      EXPECT_EQ(second_pass(*model, *ukf, nullptr, true), 0) << prediction << " " << rule;
    }
  for (const char* jacobians : {"auto", "numerical"}) {
    auto ekf = make<ExtendedKalmanFilter>({{"jacobians", text(jacobians)}});
    EXPECT_EQ(second_pass(*model, *ekf, nullptr, true), 0) << jacobians;
  }
}

TEST(FilterAllocations, RecordingAndSensitivityAddNoAllocationToAScoringLoop) {
  // A model with Θ (p = 2), varying measurement sets and empty epochs: each filter pass
  // allocates with recording on exactly what it allocates with recording off (filter.ukf: the
  // copy of Θ that Model::parameters() returns), and the sensitivity recursion nothing.
  using estgraph::plugins::ExtendedKalmanFilter;
  using estgraph::plugins::UnscentedKalmanFilter;
  auto model = linear_model(300, 5);
  std::vector<std::unique_ptr<estgraph::Filter>> filters;
  filters.push_back(make<UnscentedKalmanFilter>());
  filters.push_back(make<UnscentedKalmanFilter>({{"linear_prediction", text("off")}}));
  filters.push_back(make<ExtendedKalmanFilter>());
  for (auto& filter : filters) {
    const long without = second_pass(*model, *filter, nullptr, false);
    const long with = second_pass(*model, *filter, nullptr, true);
    EXPECT_EQ(with, without);
    estgraph::NullReporter reporter;
    estgraph::RunContext ctx = context(reporter, "test");
    estgraph::FilterResult filtered;
    filtered.record_measurement_cross_covariance = true;
    estgraph::estimation::InnovationSensitivity sensitivity;
    filter->run(*model, ctx, filtered);
    sensitivity.compute(*model, filtered);
    filter->run(*model, ctx, filtered);
    allocations = 0;
    counting = true;
    sensitivity.compute(*model, filtered);
    counting = false;
    EXPECT_EQ(allocations.load(), 0);
    EXPECT_EQ(sensitivity.parameter_dimension(), 2);
  }
}
