#include "estgraph/estimation/parameter_information.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/covariance.hpp"

namespace estgraph::estimation {

namespace {

const char* const kPrefix = "parameter information: ";
/// A component of a parameter's unit vector above this in the unobservable subspace makes its
/// bound infinite (eigenvectors of a gap ≥ tol · λ_max are accurate to about ε / tol).
constexpr double kInvolvedThreshold = 1e-6;
/// Components below this fraction of the dominant one are left out of a direction's text.
constexpr double kTextThreshold = 1e-2;
constexpr int kMaxTerms = 8;

std::string format_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

/// "b_a_x[m/s^2] - 0.98 b_g_y[rad/s]": terms ordered by their scaled weight, coefficients of
/// the physical direction normalised to 1 on the dominant term.
std::string direction_text(const Eigen::VectorXd& direction, const Eigen::VectorXd& weight,
                           const std::vector<std::string>& names) {
  std::vector<int> order(static_cast<size_t>(direction.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::abs(weight(a)) > std::abs(weight(b)); });
  const double largest = std::abs(weight(order.front()));
  std::string text;
  int terms = 0;
  for (int i : order) {
    if (std::abs(weight(i)) < kTextThreshold * largest) break;
    if (terms == kMaxTerms) {
      text += " + ...";
      break;
    }
    const double c = direction(i);
    const std::string magnitude = format_number(std::abs(c));
    const std::string term = (magnitude == "1" ? std::string() : magnitude + " ") +
                             names[static_cast<size_t>(i)];
    if (terms == 0) text = (c < 0 ? "-" : "") + term;
    else text += (c < 0 ? " - " : " + ") + term;
    ++terms;
  }
  return text;
}

}  // namespace

ParameterInformation::ParameterInformation(const Eigen::Ref<const Eigen::MatrixXd>& information,
                                           const std::vector<std::string>& names,
                                           double rank_tolerance) {
  compute(information, names, rank_tolerance);
}

void ParameterInformation::compute(const Eigen::Ref<const Eigen::MatrixXd>& information,
                                   const std::vector<std::string>& given_names,
                                   double rank_tolerance) {
  const Eigen::Index p = information.rows();
  if (information.cols() != p)
    throw ConfigError(std::string(kPrefix) + "the information matrix is " +
                      std::to_string(information.rows()) + " x " +
                      std::to_string(information.cols()) + ", expected square");
  if (!given_names.empty() && static_cast<Eigen::Index>(given_names.size()) != p)
    throw ConfigError(std::string(kPrefix) + std::to_string(given_names.size()) +
                      " parameter names for a " + std::to_string(p) + " x " + std::to_string(p) +
                      " information matrix");
  if (!(rank_tolerance >= 0.0 && rank_tolerance < 1.0))
    throw ConfigError(std::string(kPrefix) + "rank_tolerance " + format_number(rank_tolerance) +
                      " is not in [0, 1)");
  std::vector<std::string> names = given_names;
  if (names.empty())
    for (Eigen::Index i = 0; i < p; ++i) names.push_back("theta_" + std::to_string(i));
  for (Eigen::Index j = 0; j < p; ++j)
    for (Eigen::Index i = 0; i < p; ++i)
      if (!std::isfinite(information(i, j))) {
        std::ostringstream message;
        message << kPrefix << "the information matrix has a non-finite entry (" << information(i, j)
                << " at (" << i << ", " << j << "), parameters " << names[static_cast<size_t>(i)]
                << " and " << names[static_cast<size_t>(j)] << ")";
        throw NumericalError(message.str());
      }
  const double asymmetry = relative_asymmetry(information);
  if (asymmetry > 1e-8)
    throw ConfigError(std::string(kPrefix) + "the information matrix is not symmetric (relative "
                      "asymmetry " + format_number(asymmetry) + ")");
  for (Eigen::Index i = 0; i < p; ++i)
    if (information(i, i) < 0.0)
      throw NumericalError(std::string(kPrefix) + "the information of " +
                           names[static_cast<size_t>(i)] + " is negative (" +
                           format_number(information(i, i)) +
                           "): the matrix is not positive semi-definite");

  // Jacobi scaling over the touched parameters.
  scale_ = information.diagonal().cwiseSqrt();
  touched_.clear();
  for (Eigen::Index i = 0; i < p; ++i)
    if (scale_(i) > 0.0) touched_.push_back(static_cast<int>(i));
  const Eigen::Index r = static_cast<Eigen::Index>(touched_.size());
  Eigen::MatrixXd scaled(r, r);
  for (Eigen::Index b = 0; b < r; ++b)
    for (Eigen::Index a = 0; a < r; ++a) {
      const int i = touched_[static_cast<size_t>(a)], j = touched_[static_cast<size_t>(b)];
      scaled(a, b) = 0.5 * (information(i, j) + information(j, i)) / (scale_(i) * scale_(j));
    }
  eigenvalues_.resize(r);
  eigenvectors_.resize(r, r);
  if (r > 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(scaled);
    if (solver.info() != Eigen::Success)
      throw NumericalError(std::string(kPrefix) + "the eigen decomposition of the scaled "
                           "information matrix did not converge");
    eigenvalues_ = solver.eigenvalues();
    eigenvectors_ = solver.eigenvectors();
  }
  const double largest = r > 0 ? eigenvalues_(r - 1) : 0.0;

  // Classify the eigenpairs.
  unobservable_.clear();
  for (Eigen::Index i = 0; i < p; ++i)
    if (scale_(i) == 0.0) {
      UnobservableDirection untouched;
      untouched.direction = Eigen::VectorXd::Unit(p, i);
      untouched.text = names[static_cast<size_t>(i)];
      untouched.scaled_eigenvalue = 0.0;
      unobservable_.push_back(untouched);
    }
  std::vector<Eigen::Index> null_columns;
  for (Eigen::Index k = 0; k < r; ++k) {
    const double lambda = eigenvalues_(k);
    const Eigen::VectorXd v = eigenvectors_.col(k);
    Eigen::VectorXd direction = Eigen::VectorXd::Zero(p), weight = Eigen::VectorXd::Zero(p);
    Eigen::Index dominant = 0;
    v.cwiseAbs().maxCoeff(&dominant);
    for (Eigen::Index a = 0; a < r; ++a) {
      const int i = touched_[static_cast<size_t>(a)];
      weight(i) = v(a);
      direction(i) = v(a) / scale_(i);
    }
    direction /= direction(touched_[static_cast<size_t>(dominant)]);
    if (lambda < -std::max(1e-8, rank_tolerance) * largest)
      throw NumericalError(std::string(kPrefix) +
                           "the information matrix is not positive semi-definite (scaled "
                           "eigenvalue " + format_number(lambda / largest) +
                           " of the largest along " + direction_text(direction, weight, names) + ")");
    if (lambda > rank_tolerance * largest) continue;
    null_columns.push_back(k);
    UnobservableDirection d;
    d.direction = direction;
    d.text = direction_text(direction, weight, names);
    d.scaled_eigenvalue = largest > 0.0 ? lambda / largest : 0.0;
    unobservable_.push_back(d);
  }
  rank_ = static_cast<int>(r - static_cast<Eigen::Index>(null_columns.size()));
  observable_.assign(static_cast<size_t>(r), true);
  for (Eigen::Index k : null_columns) observable_[static_cast<size_t>(k)] = false;
  condition_number_ = p == 0 ? 1.0
                      : (r < p || !(eigenvalues_(0) > 0.0))
                          ? std::numeric_limits<double>::infinity()
                          : largest / eigenvalues_(0);

  // I⁺ = G Gᵀ with G = D⁻¹ V_obs Λ_obs^{-1/2} (p x rank), exactly symmetric.
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(p, rank_);
  Eigen::Index column = 0;
  for (Eigen::Index k = 0; k < r; ++k) {
    if (!observable_[static_cast<size_t>(k)]) continue;
    const double root = std::sqrt(eigenvalues_(k));
    for (Eigen::Index a = 0; a < r; ++a) {
      const int i = touched_[static_cast<size_t>(a)];
      G(i, column) = eigenvectors_(a, k) / (scale_(i) * root);
    }
    ++column;
  }
  restricted_inverse_ = Eigen::MatrixXd::Zero(p, p);
  add_gram(restricted_inverse_, G.transpose());

  // The bound.
  bound_ = ParameterBound();
  bound_.information = information;
  bound_.standard_error.resize(p);
  if (!rank_deficient()) {
    bound_.covariance = restricted_inverse_;
    bound_.standard_error = restricted_inverse_.diagonal().cwiseSqrt();
  } else {
    for (Eigen::Index i = 0; i < p; ++i) {
      double involvement = 0.0;  // squared component of e_i in the unobservable subspace
      if (scale_(i) == 0.0) {
        involvement = 1.0;
      } else {
        const Eigen::Index a = std::find(touched_.begin(), touched_.end(), static_cast<int>(i)) -
                               touched_.begin();
        for (Eigen::Index k : null_columns) involvement += eigenvectors_(a, k) * eigenvectors_(a, k);
      }
      bound_.standard_error(i) = std::sqrt(involvement) > kInvolvedThreshold
                                     ? std::numeric_limits<double>::infinity()
                                     : std::sqrt(restricted_inverse_(i, i));
    }
  }
  for (const auto& d : unobservable_) bound_.unobservable.push_back(d.text);
}

Eigen::VectorXd ParameterInformation::solve(const Eigen::Ref<const Eigen::VectorXd>& score) const {
  if (score.size() != dimension())
    throw ConfigError(std::string(kPrefix) + "the score has size " + std::to_string(score.size()) +
                      ", expected " + std::to_string(dimension()));
  // On the scaled problem: Δ = D⁻¹ V_obs Λ_obs⁻¹ V_obsᵀ D⁻¹ g (= I⁺ g, without forming I⁺).
  const Eigen::Index r = static_cast<Eigen::Index>(touched_.size());
  Eigen::VectorXd scaled_score(r);
  for (Eigen::Index a = 0; a < r; ++a) {
    const int i = touched_[static_cast<size_t>(a)];
    scaled_score(a) = score(i) / scale_(i);
  }
  Eigen::VectorXd coefficients = eigenvectors_.transpose() * scaled_score;
  for (Eigen::Index k = 0; k < r; ++k)
    coefficients(k) = observable_[static_cast<size_t>(k)] ? coefficients(k) / eigenvalues_(k) : 0.0;
  const Eigen::VectorXd scaled_step = eigenvectors_ * coefficients;
  Eigen::VectorXd step = Eigen::VectorXd::Zero(dimension());
  for (Eigen::Index a = 0; a < r; ++a) {
    const int i = touched_[static_cast<size_t>(a)];
    step(i) = scaled_step(a) / scale_(i);
  }
  return step;
}

ParameterBound parameter_bound(const Eigen::Ref<const Eigen::MatrixXd>& information,
                               const std::vector<std::string>& names, double rank_tolerance) {
  return ParameterInformation(information, names, rank_tolerance).bound();
}

InformationStep solve_information(const Eigen::Ref<const Eigen::MatrixXd>& information,
                                  const Eigen::Ref<const Eigen::VectorXd>& score,
                                  const std::vector<std::string>& names, double rank_tolerance) {
  const ParameterInformation analysis(information, names, rank_tolerance);
  InformationStep out;
  out.step = analysis.solve(score);
  out.rank = analysis.rank();
  out.rank_deficient = analysis.rank_deficient();
  out.condition_number = analysis.condition_number();
  out.unobservable = analysis.bound().unobservable;
  return out;
}

}  // namespace estgraph::estimation
