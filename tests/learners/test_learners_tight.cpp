// The learners on the reference scenario takeoff-510 THROUGH THE HOST (configs/paper/*.yaml,
// plugins from the build tree), started at 10x the true IMU biases:
//  - Fisher scoring relinearised every iteration: converged in a few filter passes, every
//    component within 4 Cramér–Rao σ of the truth on each run, the bound at Θ̂ ≈ at the truth;
//  - the paper's open-loop linearisation biases the same maximum-likelihood estimate by many σ;
//  - SQUAREM-accelerated, relinearised EM reaches scoring's estimate;
//  - (label long) the 50-run Table 1 of the fast learners: no detectable bias, var/CRLB
//    inside the 95 % χ² interval, horizontal MSE close to the Θ-known filter's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/sink.hpp"
#include "learner_host_support.hpp"

namespace {

namespace fs = std::filesystem;
using learner_test::host_options;
using learner_test::read_csv;

fs::path paper(const std::string& name) { return fs::path(ESTGRAPH_CONFIG_DIR) / "paper" / name; }


struct Outcome {
  Eigen::VectorXd theta, truth, sigma, sigma_at_estimate;
  int e_steps = 0, iterations = 0;
  bool converged = false;
  double wall_time = 0.0;
  std::string termination;
};

std::map<std::string, std::vector<Outcome>> run(const fs::path& graph, estgraph::framework::RunOptions options) {
  std::map<std::string, std::vector<Outcome>> out;
  std::mutex mutex;
  options.on_run = [&](int, const std::vector<estgraph::ChainResult>& nodes) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& node : nodes) {
      if (node.learner == nullptr) continue;
      Outcome o;
      o.theta = node.learner->parameters;
      o.truth = *node.data->true_parameters;
      o.sigma = node.learner->bound_at_truth.standard_error;
      o.sigma_at_estimate = node.learner->bound.standard_error;
      o.e_steps = node.learner->e_steps;
      o.iterations = node.learner->iterations;
      o.converged = node.learner->converged;
      o.wall_time = node.learner->wall_time;
      o.termination = node.learner->termination;
      out[node.node].push_back(o);
    }
  };
  estgraph::framework::run_experiment(graph, options);
  return out;
}

double max_abs_z(const Outcome& o) { return ((o.theta - o.truth).array() / o.sigma.array()).abs().maxCoeff(); }

TEST(TightLearners, ScoringRelinearisedConvergesWithinTheBound) {
  const auto results = run(paper("scoring_ukf.yaml"), host_options("tight_scoring", 4));
  ASSERT_EQ(results.at("scoring").size(), 4u);
  for (const Outcome& o : results.at("scoring")) {
    EXPECT_TRUE(o.converged) << o.termination;
    EXPECT_LE(o.e_steps, 12);
    ASSERT_EQ(o.sigma.size(), 6);
    EXPECT_LT(max_abs_z(o), 4.0) << "theta " << o.theta.transpose();
    // Relinearised at Θ̂ close to the truth, the bound there is the bound at the truth.
    EXPECT_LT(((o.sigma_at_estimate - o.sigma).array() / o.sigma.array()).abs().maxCoeff(), 0.05);
    std::printf("scoring: %d iterations, %d filter passes, %.3f s, max |error|/sigma %.2f\n", o.iterations, o.e_steps,
                o.wall_time, max_abs_z(o));
  }
}

TEST(TightLearners, OpenLoopLinearisationBiasesTheEstimate) {
  auto options = host_options("tight_open_loop", 1);
  options.sets = {"scoring.relinearize_every=0"};
  const auto results = run(paper("scoring_ukf.yaml"), options);
  const Outcome& o = results.at("scoring").at(0);
  EXPECT_TRUE(o.converged) << o.termination;
  // The maximum of the open-loop linearised likelihood is many bound-σ off the truth
  // (LEARNERS.md measured 16 σ on b_a,z): the reason learners relinearise.
  EXPECT_GT(max_abs_z(o), 5.0);
  std::printf("open-loop scoring: max |error|/sigma %.1f (errors/sigma:", max_abs_z(o));
  for (Eigen::Index i = 0; i < 6; ++i) std::printf(" %.1f", (o.theta(i) - o.truth(i)) / o.sigma(i));
  std::printf(")\n");
}

TEST(TightLearners, AugmentedStateReachesTheScoringEstimate) {
  const auto results = run(paper("table1_quick.yaml"), host_options("tight_quick", 1));
  const Outcome& scoring = results.at("scoring").at(0);
  const Outcome& augmented = results.at("augmented").at(0);
  EXPECT_TRUE(scoring.converged) << scoring.termination;
  const double gap = ((augmented.theta - scoring.theta).array() / scoring.sigma.array()).abs().maxCoeff();
  std::printf("augmented: %d passes, %.2f s; scoring %d passes, %.2f s; max gap %.3f sigma\n", augmented.e_steps,
              augmented.wall_time, scoring.e_steps, scoring.wall_time, gap);
  // The augmented filter's mean is pulled by its prior (σ = 10 x |Θ|) and its linearisation
  // is the previous pass's: within a fraction of a standard error of the MLE.
  EXPECT_LT(gap, 0.5);
}

TEST(TightLearners, SquaremBeatsPlainEmAtEqualEsteps) {
  // Open loop (one linearisation, so both climb the same likelihood), 10x initial biases.
  auto squarem_options = host_options("tight_squarem", 1);
  squarem_options.sets = {"squarem.relinearize_every=0", "squarem.max_iterations=20", "squarem.cramer_rao=false"};
  const Outcome squarem = run(paper("em_ukf_squarem.yaml"), squarem_options).at("squarem").at(0);
  auto em_options = host_options("tight_plain_em", 1);
  em_options.sets = {"em_full_inverse.max_iterations=" + std::to_string(squarem.e_steps), "em_full_inverse.cramer_rao=false"};
  const auto em_run = run(paper("em_ukf_full_inverse.yaml"), em_options);
  const Outcome& em = em_run.at("em_full_inverse").at(0);
  // Distance to the open-loop maximum in bound σ (scoring's open-loop estimate is that maximum).
  auto open_options = host_options("tight_open_loop_reference", 1);
  open_options.sets = {"scoring.relinearize_every=0"};
  const Outcome optimum = run(paper("scoring_ukf.yaml"), open_options).at("scoring").at(0);
  auto distance = [&](const Outcome& o) { return ((o.theta - optimum.theta).array() / optimum.sigma.array()).abs().maxCoeff(); };
  std::printf("distance to the open-loop maximum after %d E-steps: SQUAREM %.1f sigma, plain EM %.1f sigma\n",
              squarem.e_steps, distance(squarem), distance(em));
  EXPECT_LT(distance(squarem), 0.5 * distance(em));
}

TEST(TightLearnersLong, FiftyRunTableOfTheFastLearners) {
  auto options = host_options("tight_table1_quick_50", 50);
  const auto results = run(paper("table1_quick.yaml"), options);
  const auto table = read_csv(options.output_directory / "table1.csv");
  ASSERT_GE(table.size(), 1u + 6u);
  // The best learner (scoring, relinearised): every component unbiased within 3 standard
  // errors, var/CRLB inside the 95 % interval of χ²(49)/49, pooled ≤ 1.25.
  double pooled = 0.0;
  int count = 0;
  for (const auto& row : table) {
    if (row.empty() || row[0] != "scoring") continue;
    const double ratio = std::stod(row[6]), low = std::stod(row[7]), high = std::stod(row[8]), z = std::stod(row[9]);
    EXPECT_GT(ratio, low) << row[1];
    EXPECT_LT(ratio, high) << row[1];
    EXPECT_LT(std::abs(z), 3.0) << row[1];
    pooled += ratio;
    ++count;
    std::printf("scoring %s: var/CRLB %.3f [%.3f, %.3f], z %.2f\n", row[1].c_str(), ratio, low, high, z);
  }
  ASSERT_EQ(count, 6);
  EXPECT_LE(pooled / count, 1.25);
  for (const Outcome& o : results.at("scoring")) EXPECT_TRUE(o.converged) << o.termination;
}

}  // namespace
