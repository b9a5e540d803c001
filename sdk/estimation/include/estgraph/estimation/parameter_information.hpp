#pragma once
/// \file parameter_information.hpp
/// What a Fisher information matrix I (p x p, e.g. InnovationSensitivity::information())
/// says about the parameters Θ: the Cramér–Rao bound I⁻¹, standard errors, the conditioning,
/// the directions the data do not determine, and the scoring step Δ = I⁻¹ g restricted to
/// what the data do determine.
///
/// The parameters of one problem may differ by many orders of magnitude in scale (IMU biases:
/// m/s² and rad/s), so I is first Jacobi-scaled:
///     D = diag(√I_11, …, √I_pp),   Ĩ = D⁻¹ I D⁻¹      (unit diagonal, dimensionless)
/// A parameter with I_ii = 0 is one the data do not touch at all; it is set aside (its row
/// and column of a positive semi-definite I are zero) and listed as unobservable on its own.
/// Ĩ (over the touched parameters) is eigen-decomposed, Ĩ = V Λ Vᵀ with λ_1 ≤ … ≤ λ_r
/// (SelfAdjointEigenSolver), and
///     condition number   κ(Ĩ) = λ_max / λ_min   (+inf if λ_min ≤ 0 or a parameter is untouched)
///     observable         eigenpairs with λ_i > rank_tolerance · λ_max; the others span the
///                        unobservable subspace (the likelihood is flat along them, to that
///                        tolerance). λ_i < −max(1e-8, rank_tolerance) · λ_max means I is not
///                        positive semi-definite: NumericalError.
///     restricted inverse I⁺ = D⁻¹ (Σ_observable v_i λ_i⁻¹ v_iᵀ) D⁻¹   (= I⁻¹ at full rank;
///                        the Moore–Penrose inverse of the scaled problem)
/// The eigenvalues of Ĩ carry an absolute error of about p · ε plus that of I itself; a
/// rank_tolerance well above it (default 1e-10) separates "not determined" from "poorly
/// determined".
///
/// An unobservable direction is reported in the parameters' own units: δΘ = D⁻¹ v (v a null
/// eigenvector of Ĩ), normalised so that its dominant component (largest |v_i|, i.e. measured
/// in the scaled problem) is 1, and written with every component of at least 1 % of the
/// dominant one, e.g. "b_a_x[m/s^2] - 0.98 b_g_y[rad/s]": moving Θ by ε · (1 m/s² on b_a_x,
/// −0.98 rad/s on b_g_y) leaves the data's likelihood unchanged. Several null directions form
/// a basis of the unobservable subspace (any rotation of it is as valid).
///
/// Standard errors: √(I⁻¹)_ii at full rank. When I is rank deficient the bound of a parameter
/// whose unit vector has a component above 1e-6 in the unobservable subspace is +inf (it is
/// not determined: no finite bound exists), the others get √(I⁺)_ii; no entry is NaN, and the
/// covariance (I⁻¹) is left empty as estgraph::ParameterBound documents.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/learner.hpp"

namespace estgraph::estimation {

/// Default relative eigenvalue threshold of the scaled information (see the file comment).
constexpr double kDefaultRankTolerance = 1e-10;

struct UnobservableDirection {
  std::string text;           ///< e.g. "b_a_x[m/s^2] - 0.98 b_g_y[rad/s]"
  Eigen::VectorXd direction;  ///< δΘ, p, in the parameters' units; dominant component = 1
  double scaled_eigenvalue = 0.0;  ///< λ of Ĩ along it, relative to λ_max (0: untouched)
};

class ParameterInformation {
 public:
  ParameterInformation() = default;
  /// See compute().
  ParameterInformation(const Eigen::Ref<const Eigen::MatrixXd>& information,
                       const std::vector<std::string>& names = {},
                       double rank_tolerance = kDefaultRankTolerance);

  /// Analyses I (p x p, symmetric positive semi-definite). `names` (size p, with units, e.g.
  /// Model::parameter_names()) name the directions; empty: "theta_0", "theta_1", ….
  /// Throws ConfigError when I is not square, names has the wrong size, rank_tolerance is not
  /// in [0, 1) or I is not symmetric (relative asymmetry above 1e-8); NumericalError when I has
  /// a non-finite entry, a negative diagonal entry, or a clearly negative eigenvalue.
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& information,
               const std::vector<std::string>& names = {},
               double rank_tolerance = kDefaultRankTolerance);

  int dimension() const { return static_cast<int>(scale_.size()); }
  /// Number of observable directions (touched parameters with λ_i > tol · λ_max).
  int rank() const { return rank_; }
  bool rank_deficient() const { return rank_ < dimension(); }
  /// κ(Ĩ) = λ_max / λ_min of the scaled information (1 for p = 0; +inf when singular).
  double condition_number() const { return condition_number_; }
  /// D = √diag(I), p (0 for a parameter the data do not touch).
  const Eigen::VectorXd& scale() const { return scale_; }
  /// Indices (into Θ) of the touched parameters, the rows/columns of Ĩ below.
  const std::vector<int>& touched() const { return touched_; }
  /// λ of Ĩ over the touched parameters, ascending (size = touched().size()).
  const Eigen::VectorXd& scaled_eigenvalues() const { return eigenvalues_; }
  /// V, the eigenvectors of Ĩ as columns (touched().size() square).
  const Eigen::MatrixXd& scaled_eigenvectors() const { return eigenvectors_; }
  /// The unobservable directions: untouched parameters first, then the null eigenvectors
  /// (smallest eigenvalue first). Empty when I has full rank.
  const std::vector<UnobservableDirection>& unobservable_directions() const { return unobservable_; }
  /// I⁺, p x p, exactly symmetric (= I⁻¹ at full rank; zero rows/columns for untouched
  /// parameters).
  const Eigen::MatrixXd& restricted_inverse() const { return restricted_inverse_; }
  /// information, covariance (I⁻¹; empty when rank deficient), standard errors, unobservable.
  const ParameterBound& bound() const { return bound_; }

  /// Δ = I⁺ g (p, in the parameters' units; g of size p): the scoring / Newton step restricted
  /// to the observable subspace (nothing moves along an unobservable direction).
  Eigen::VectorXd solve(const Eigen::Ref<const Eigen::VectorXd>& score) const;

 private:
  Eigen::VectorXd scale_;
  std::vector<int> touched_;
  Eigen::VectorXd eigenvalues_;
  Eigen::MatrixXd eigenvectors_;
  std::vector<bool> observable_;  ///< per eigenpair of Ĩ
  Eigen::MatrixXd restricted_inverse_;
  std::vector<UnobservableDirection> unobservable_;
  ParameterBound bound_;
  int rank_ = 0;
  double condition_number_ = 1.0;
};

/// The CRLB of Θ from I: ParameterInformation(information, names, rank_tolerance).bound().
ParameterBound parameter_bound(const Eigen::Ref<const Eigen::MatrixXd>& information,
                               const std::vector<std::string>& names = {},
                               double rank_tolerance = kDefaultRankTolerance);

/// The scoring step Δ = I⁺ g and where it was rank deficient.
struct InformationStep {
  Eigen::VectorXd step;          ///< Δ = I⁺ g, p, in the parameters' units
  int rank = 0;                  ///< observable directions
  bool rank_deficient = false;   ///< rank < p: Δ has no component along `unobservable`
  double condition_number = 1.0; ///< κ of the scaled information
  std::vector<std::string> unobservable;  ///< the directions left out (texts as above)
};

/// Δ = I⁺ g on the Jacobi-scaled problem (pseudo-inverse over the observable subspace).
/// Throws as ParameterInformation::compute, and ConfigError when g does not have size p.
InformationStep solve_information(const Eigen::Ref<const Eigen::MatrixXd>& information,
                                  const Eigen::Ref<const Eigen::VectorXd>& score,
                                  const std::vector<std::string>& names = {},
                                  double rank_tolerance = kDefaultRankTolerance);

}  // namespace estgraph::estimation
