#include "estgraph/estimation/covariance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace estgraph::estimation {

void symmetrize(Eigen::Ref<Eigen::MatrixXd> P) {
  const Eigen::Index n = P.rows();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double mean = 0.5 * (P(i, j) + P(j, i));
      P(i, j) = mean;
      P(j, i) = mean;
    }
}

void subtract_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W) {
  P.selfadjointView<Eigen::Lower>().rankUpdate(W.transpose(), -1.0);
  mirror_lower_triangle(P);
}

void add_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W) {
  P.selfadjointView<Eigen::Lower>().rankUpdate(W.transpose(), 1.0);
  mirror_lower_triangle(P);
}

void joseph_update(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& K,
                   const Eigen::Ref<const Eigen::MatrixXd>& H,
                   const Eigen::Ref<const Eigen::MatrixXd>& R, JosephWorkspace& workspace) {
  const Eigen::Index n = P.rows();
  const Eigen::Index m = H.rows();
  workspace.I_minus_KH.resize(n, n);
  workspace.product.resize(n, n);
  workspace.K_R.resize(n, m);
  workspace.I_minus_KH.noalias() = -K * H;
  workspace.I_minus_KH.diagonal().array() += 1.0;
  workspace.product.noalias() = workspace.I_minus_KH * P;
  workspace.K_R.noalias() = K * R;
  P.noalias() = workspace.product * workspace.I_minus_KH.transpose();
  P.noalias() += workspace.K_R * K.transpose();
  symmetrize(P);
}

double relative_asymmetry(const Eigen::Ref<const Eigen::MatrixXd>& P) {
  if (P.rows() != P.cols()) return std::numeric_limits<double>::infinity();
  if (P.size() == 0) return 0.0;
  const double scale = P.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return 0.0;
  return (P - P.transpose()).cwiseAbs().maxCoeff() / scale;
}

}  // namespace estgraph::estimation
