// "Hot paths allocate nothing": after a first pass over a model, filter.kalman and
// smoother.rts run again (as in an EM loop) without any per-epoch heap allocation. The one
// allocation left per pass is the copy of Θ that Model::parameters() returns by value; a model
// without Θ gives a pass with no allocation at all. malloc is
// interposed in this executable (glibc: the executable's definition wins for every shared
// library too) and counted only while `counting` is set.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "estgraph/estimation/innovation_sensitivity.hpp"
#include "linear_gaussian_fixture.hpp"

#include "../support/allocation_counter.hpp"

using allocation_counter::allocations;
using allocation_counter::counting;

namespace {

long allocations_of_second_pass(const estgraph::Model& model) {
  estgraph::NullReporter reporter;
  estgraph::RunContext context;
  context.reporter = &reporter;
  context.node = "kf";
  estgraph::plugins::KalmanFilter kf(estgraph::Parameters("kf", {}));
  estgraph::plugins::RtsSmoother rts(estgraph::Parameters("rts", {}));
  estgraph::FilterResult filtered;
  estgraph::SmootherResult smoothed;
  kf.run(model, context, filtered);
  rts.run(model, filtered, context, smoothed);
  const double first_likelihood = filtered.log_likelihood;
  allocations = 0;
  counting = true;
  kf.run(model, context, filtered);
  rts.run(model, filtered, context, smoothed);
  counting = false;
  EXPECT_EQ(filtered.log_likelihood, first_likelihood);
  return allocations.load();
}

}  // namespace

TEST(KalmanAllocations, InterpositionCountsAllocations) {
  // The counter itself must work, or the tests below could not fail.
  allocations = 0;
  counting = true;
  Eigen::MatrixXd* M = new Eigen::MatrixXd(50, 50);
  counting = false;
  delete M;
  EXPECT_GE(allocations.load(), 1);
}

TEST(KalmanAllocations, SecondPassAllocatesNothingPerEpoch) {
  // Θ present: exactly the one copy returned by Model::parameters(), whatever T.
  EXPECT_EQ(allocations_of_second_pass(*fixture::simulate_and_bind(200, 21)), 1);
  EXPECT_EQ(allocations_of_second_pass(*fixture::simulate_and_bind(2000, 21)), 1);
  // No Θ: nothing at all.
  using estgraph::Value;
  auto without_theta =
      fixture::simulate_and_bind(300, 23, {{"B", Value()}, {"theta", Value()}});
  ASSERT_EQ(without_theta->parameter_dimension(), 0);
  EXPECT_EQ(allocations_of_second_pass(*without_theta), 0);
}

TEST(KalmanAllocations, SecondPassWithVariableMeasurementSizesAllocatesNothingPerEpoch) {
  using estgraph::Value;
  auto model = fixture::simulate_and_bind(
      200, 22,
      {{"observed_rows", Value::list({Value::list({Value::integer(0)}), Value::list({}),
                                      Value::list({Value::integer(2), Value::integer(1)}),
                                      Value::list({Value::integer(0), Value::integer(1),
                                                   Value::integer(2)})})}});
  EXPECT_EQ(allocations_of_second_pass(*model), 1);
}

TEST(KalmanAllocations, SecondPassRecordingCrossCovarianceAndSensitivityAllocateNothing) {
  // An EM / scoring loop: filter.kalman with P_xy recorded, then the sensitivity recursion.
  // The filter pass allocates what it allocates without recording (the copy of Θ); the
  // recursion allocates nothing once it has run on these sizes.
  using estgraph::Value;
  auto model = fixture::simulate_and_bind(
      300, 24,
      {{"observed_rows", Value::list({Value::list({Value::integer(0)}), Value::list({}),
                                      Value::list({Value::integer(2), Value::integer(1)}),
                                      Value::list({Value::integer(0), Value::integer(1),
                                                   Value::integer(2)})})}});
  estgraph::NullReporter reporter;
  estgraph::RunContext context;
  context.reporter = &reporter;
  context.node = "kf";
  estgraph::plugins::KalmanFilter kf(estgraph::Parameters("kf", {}));
  estgraph::FilterResult filtered;
  filtered.record_measurement_cross_covariance = true;
  estgraph::estimation::InnovationSensitivity sensitivity;
  kf.run(*model, context, filtered);
  sensitivity.compute(*model, filtered);
  const Eigen::VectorXd first_score = sensitivity.score();
  allocations = 0;
  counting = true;
  kf.run(*model, context, filtered);
  counting = false;
  EXPECT_EQ(allocations.load(), 1);  // Model::parameters(), as without recording
  allocations = 0;
  counting = true;
  sensitivity.compute(*model, filtered);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(sensitivity.score(), first_score);
  EXPECT_EQ(filtered.measurement_cross_covariance.size(), filtered.filtered_mean.size());
}
