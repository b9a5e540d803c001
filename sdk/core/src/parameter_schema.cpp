#include "estgraph/parameter_schema.hpp"

#include "estgraph/error.hpp"

namespace estgraph {

const char* parameter_type_name(ParameterType type) {
  switch (type) {
    case ParameterType::Boolean: return "boolean";
    case ParameterType::Integer: return "integer";
    case ParameterType::Real: return "real";
    case ParameterType::String: return "string";
    case ParameterType::Choice: return "choice";
    case ParameterType::Path: return "path";
    case ParameterType::Vector: return "vector";
    case ParameterType::Matrix: return "matrix";
    case ParameterType::StringList: return "string list";
    case ParameterType::Tree: return "tree";
    case ParameterType::InputFile: return "input file";
  }
  return "?";
}

ParameterSchema& ParameterSchema::add(ParameterSpec spec) {
  if (find(spec.name) != nullptr)
    throw Error("parameter schema declares '" + spec.name + "' twice");
  specs_.push_back(std::move(spec));
  return *this;
}

namespace {
ParameterSpec make(const std::string& name, ParameterType type, std::optional<Value> fallback,
                   const std::string& unit, const std::string& doc) {
  ParameterSpec s;
  s.name = name;
  s.type = type;
  s.required = false;
  s.default_value = std::move(fallback);
  s.unit = unit;
  s.doc = doc;
  return s;
}
}  // namespace

ParameterSchema& ParameterSchema::boolean(const std::string& name, bool fallback, const std::string& doc) {
  return add(make(name, ParameterType::Boolean, Value::boolean(fallback), "", doc));
}
ParameterSchema& ParameterSchema::integer(const std::string& name, std::int64_t fallback,
                                          const std::string& unit, const std::string& doc,
                                          std::optional<double> minimum, std::optional<double> maximum) {
  ParameterSpec s = make(name, ParameterType::Integer, Value::integer(fallback), unit, doc);
  s.minimum = minimum;
  s.maximum = maximum;
  return add(std::move(s));
}
ParameterSchema& ParameterSchema::real(const std::string& name, double fallback, const std::string& unit,
                                       const std::string& doc, std::optional<double> minimum,
                                       std::optional<double> maximum) {
  ParameterSpec s = make(name, ParameterType::Real, Value::real(fallback), unit, doc);
  s.minimum = minimum;
  s.maximum = maximum;
  return add(std::move(s));
}
ParameterSchema& ParameterSchema::string(const std::string& name, const std::string& fallback,
                                         const std::string& doc) {
  return add(make(name, ParameterType::String, Value::string(fallback), "", doc));
}
ParameterSchema& ParameterSchema::choice(const std::string& name, const std::string& fallback,
                                         std::vector<std::string> choices, const std::string& doc) {
  ParameterSpec s = make(name, ParameterType::Choice, Value::string(fallback), "", doc);
  s.choices = std::move(choices);
  return add(std::move(s));
}
ParameterSchema& ParameterSchema::path(const std::string& name, const std::string& fallback,
                                       const std::string& doc) {
  return add(make(name, ParameterType::Path, Value::string(fallback), "", doc));
}

ParameterSchema& ParameterSchema::input_file(const std::string& name, const std::string& fallback,
                                             const std::string& doc) {
  return add(make(name, ParameterType::InputFile, Value::string(fallback), "", doc));
}
ParameterSchema& ParameterSchema::vector(const std::string& name, const Eigen::VectorXd& fallback,
                                         const std::string& unit, const std::string& doc) {
  return add(make(name, ParameterType::Vector, Value::from_vector(fallback), unit, doc));
}
ParameterSchema& ParameterSchema::matrix(const std::string& name, const Eigen::MatrixXd& fallback,
                                         const std::string& unit, const std::string& doc) {
  return add(make(name, ParameterType::Matrix, Value::from_matrix(fallback), unit, doc));
}
ParameterSchema& ParameterSchema::string_list(const std::string& name, std::vector<std::string> fallback,
                                              const std::string& doc) {
  Value::List items;
  for (auto& s : fallback) items.push_back(Value::string(std::move(s)));
  return add(make(name, ParameterType::StringList, Value::list(std::move(items)), "", doc));
}
ParameterSchema& ParameterSchema::tree(const std::string& name, const std::string& doc) {
  return add(make(name, ParameterType::Tree, Value(), "", doc));
}
ParameterSchema& ParameterSchema::optional(const std::string& name, ParameterType type,
                                           const std::string& unit, const std::string& doc) {
  return add(make(name, type, Value(), unit, doc));
}
ParameterSchema& ParameterSchema::required(const std::string& name, ParameterType type,
                                           const std::string& unit, const std::string& doc) {
  ParameterSpec s = make(name, type, std::nullopt, unit, doc);
  s.required = true;
  return add(std::move(s));
}

const ParameterSpec* ParameterSchema::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace estgraph
