#include "estgraph/navigation/ins_model_parameters.hpp"

#include <cmath>

#include "estgraph/error.hpp"

namespace estgraph::navigation::ins_model {

std::optional<double> optional_real(const Parameters& params, const std::string& name, bool positive) {
  if (!params.has(name)) return std::nullopt;
  const double value = params.real(name);
  if (!std::isfinite(value) || (positive ? !(value > 0.0) : !(value >= 0.0)))
    params.fail(name, std::string("must be finite and ") + (positive ? "> 0" : ">= 0"));
  return value;
}

std::optional<Eigen::Vector3d> optional_sigma3(const Parameters& params, const std::string& name) {
  if (!params.has(name)) return std::nullopt;
  const Eigen::VectorXd v = params.vector(name);
  Eigen::Vector3d out;
  if (v.size() == 1) {
    out.setConstant(v(0));
  } else if (v.size() == 3) {
    out = v;
  } else {
    params.fail(name, "must be one number (all axes) or a list of 3 (north, east, down)");
  }
  if (!out.allFinite() || !(out.array() > 0.0).all()) params.fail(name, "every sigma must be finite and > 0");
  return out;
}

Eigen::VectorXd parameter_vector(const Parameters& params, const std::string& name) {
  Eigen::VectorXd v = params.vector(name);
  if (v.size() != 6)
    params.fail(name, "must have 6 entries [b_a x, y, z (m/s^2), b_g x, y, z (rad/s)], got " +
                          std::to_string(v.size()));
  if (!v.allFinite()) params.fail(name, "every entry must be finite");
  return v;
}

const Value* find_attribute(const DataSet& data, const std::string& name) {
  auto it = data.attributes.find(name);
  return it == data.attributes.end() ? nullptr : &it->second;
}

// A positive real from the parameters, else the data set's attribute, else `fallback` (when
// given), else a DataError naming both.
double resolve(const std::optional<double>& given, const DataSet& data, const std::string& attribute,
               const std::string& node, const std::string& parameter, std::optional<double> fallback,
               const std::string& plugin) {
  if (given) return *given;
  if (const Value* value = find_attribute(data, attribute)) {
    double x = 0.0;
    try {
      x = value->as_real();
    } catch (const ConfigError& e) {
      throw DataError("data set '" + data.name + "', attribute '" + attribute + "': " + e.what());
    }
    if (!std::isfinite(x) || x < 0.0)
      throw DataError("data set '" + data.name + "', attribute '" + attribute + "' must be >= 0, got " +
                      std::to_string(x));
    return x;
  }
  if (fallback) return *fallback;
  throw DataError("node '" + node + "' (" + plugin + "): parameter '" + parameter +
                  "' is not set and data set '" + data.name + "' has no attribute '" + attribute +
                  "' to take it from; set the parameter");
}

std::optional<Eigen::Vector3d> vector3_attribute(const DataSet& data, const std::string& name) {
  const Value* value = find_attribute(data, name);
  if (value == nullptr) return std::nullopt;
  Eigen::VectorXd v;
  try {
    v = value->as_vector();
  } catch (const ConfigError& e) {
    throw DataError("data set '" + data.name + "', attribute '" + name + "': " + e.what());
  }
  if (v.size() != 3 || !v.allFinite())
    throw DataError("data set '" + data.name + "', attribute '" + name + "' must be 3 finite numbers");
  return Eigen::Vector3d(v);
}

}  // namespace estgraph::navigation::ins_model
