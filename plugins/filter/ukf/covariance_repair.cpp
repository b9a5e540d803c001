#include "covariance_repair.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/covariance.hpp"

namespace estgraph::plugins {

CovarianceRepair::CovarianceRepair(Policy policy, double relative_floor)
    : policy_(policy), relative_floor_(relative_floor) {}

void CovarianceRepair::repair(Eigen::Ref<Eigen::MatrixXd> P, const char* what, int epoch,
                              const std::string& failure) {
  if (policy_ == Policy::None) throw NumericalError(failure);
  if (!P.allFinite()) throw NumericalError(failure + "; not repaired: it has non-finite entries");
  // Failure path only: allocating here is fine.
  const Eigen::MatrixXd symmetric = 0.5 * (P + P.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric);
  const Eigen::VectorXd& lambda = solver.eigenvalues();
  const double largest = lambda.maxCoeff();
  if (!(largest > 0.0))
    throw NumericalError(failure + "; not repaired: it has no positive eigenvalue");
  const double floor = relative_floor_ * largest;
  P = solver.eigenvectors() * lambda.cwiseMax(floor).asDiagonal() *
      solver.eigenvectors().transpose();
  estimation::mirror_lower_triangle(P);
  records_.push_back(Record{epoch, what, lambda.minCoeff()});
}

void CovarianceRepair::report(const RunContext& context, const std::string& plugin) const {
  if (records_.empty()) return;
  context.count("covariance_repairs", static_cast<double>(records_.size()));
  std::ostringstream message;
  message.precision(3);
  message << plugin << ": " << records_.size()
          << " covariance(s) were not positive definite and were replaced by the nearest "
             "positive-definite matrix (repair: nearest_pd, eigenvalue floor "
          << relative_floor_ << " x largest): ";
  const size_t shown = std::min<size_t>(records_.size(), 10);
  for (size_t i = 0; i < shown; ++i) {
    if (i > 0) message << "; ";
    message << records_[i].what << " at epoch " << records_[i].epoch << " (smallest eigenvalue "
            << records_[i].smallest_eigenvalue << ")";
  }
  if (records_.size() > shown) message << "; ... and " << records_.size() - shown << " more";
  context.warning(message.str());
}

}  // namespace estgraph::plugins
