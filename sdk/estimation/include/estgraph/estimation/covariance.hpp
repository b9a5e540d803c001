#pragma once
/// \file covariance.hpp
/// Small helpers that keep covariance matrices exactly symmetric (DESIGN.md: "symmetric
/// covariance updates (Joseph form or symmetrize)"). None of them allocates when the
/// workspace arguments already have the right size.

#include <Eigen/Core>

namespace estgraph::estimation {

/// P ← ½ (P + Pᵀ), in place; P is n x n.
void symmetrize(Eigen::Ref<Eigen::MatrixXd> P);

/// Copies the lower triangle of a square matrix to its upper triangle (exact symmetry).
inline void mirror_lower_triangle(Eigen::Ref<Eigen::MatrixXd> M) {
  M.triangularView<Eigen::StrictlyUpper>() = M.transpose();
}

/// P ← P − Wᵀ W, exactly symmetric (a rank-k update of the lower triangle, mirrored).
/// P is n x n, W is k x n. This is the Kalman covariance update in square-root form:
/// with S = L Lᵀ and W = L⁻¹ H P, P − P Hᵀ S⁻¹ H P = P − Wᵀ W.
void subtract_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W);

/// P ← P + Wᵀ W, exactly symmetric; P is n x n, W is k x n.
void add_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W);

/// Joseph-form measurement update, valid for any gain K (not only the optimal one):
///     P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ        (Bucy & Joseph 1968; Groves 2013 eq. 3.58)
/// P is n x n, K is n x m, H is m x n, R is m x m. The workspace is resized on first use and
/// reused afterwards. The result is symmetrized.
struct JosephWorkspace {
  Eigen::MatrixXd I_minus_KH;      ///< n x n
  Eigen::MatrixXd product;         ///< n x n, (I − K H) P
  Eigen::MatrixXd K_R;             ///< n x m
};
void joseph_update(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& K,
                   const Eigen::Ref<const Eigen::MatrixXd>& H,
                   const Eigen::Ref<const Eigen::MatrixXd>& R, JosephWorkspace& workspace);

/// Largest |P(i,j) − P(j,i)| relative to max |P(i,j)| (0 for an exactly symmetric or empty
/// matrix, +inf for a non-square one), for input checks.
double relative_asymmetry(const Eigen::Ref<const Eigen::MatrixXd>& P);

}  // namespace estgraph::estimation
