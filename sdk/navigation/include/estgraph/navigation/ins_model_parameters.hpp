#pragma once
/// \file ins_model_parameters.hpp
/// Parameter and data-set attribute helpers shared by the INS error-state models
/// (model.tight_ins_gps, model.loose_ins_gps): optional noise levels and prior sigmas, the
/// 6-entry bias vectors Θ, values taken from the parameters else the data set's attributes.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "estgraph/data_set.hpp"
#include "estgraph/parameters.hpp"

namespace estgraph::navigation::ins_model {

/// A real parameter when given: finite and > 0 (`positive`) or >= 0; ConfigError otherwise.
std::optional<double> optional_real(const Parameters& params, const std::string& name, bool positive);
/// One number (all axes) or 3 (north, east, down), each finite and > 0, when given.
std::optional<Eigen::Vector3d> optional_sigma3(const Parameters& params, const std::string& name);
/// A Θ-shaped parameter: 6 finite entries [b_a x y z (m/s²), b_g x y z (rad/s)].
Eigen::VectorXd parameter_vector(const Parameters& params, const std::string& name);
/// The attribute, or nullptr.
const Value* find_attribute(const DataSet& data, const std::string& name);
/// `given`, else the data set's attribute (>= 0), else `fallback`, else a DataError naming the
/// node (`plugin` in the message), the parameter and the attribute.
double resolve(const std::optional<double>& given, const DataSet& data, const std::string& attribute,
               const std::string& node, const std::string& parameter, std::optional<double> fallback,
               const std::string& plugin);
/// A 3-vector attribute when present (DataError when it is not 3 finite numbers).
std::optional<Eigen::Vector3d> vector3_attribute(const DataSet& data, const std::string& name);

}  // namespace estgraph::navigation::ins_model
