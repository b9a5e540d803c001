#include "estgraph/value.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "estgraph/error.hpp"

namespace estgraph {

std::string SourceLocation::str() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out;
}

Value::Value() = default;

Value Value::null(SourceLocation where) {
  Value v;
  v.location_ = std::move(where);
  return v;
}

Value Value::boolean(bool b, SourceLocation where) {
  Value v;
  v.kind_ = Kind::Boolean;
  v.bool_ = b;
  v.location_ = std::move(where);
  return v;
}
Value Value::integer(std::int64_t i, SourceLocation where) {
  Value v;
  v.kind_ = Kind::Integer;
  v.integer_ = i;
  v.location_ = std::move(where);
  return v;
}
Value Value::real(double x, SourceLocation where) {
  Value v;
  v.kind_ = Kind::Real;
  v.real_ = x;
  v.location_ = std::move(where);
  return v;
}
Value Value::string(std::string s, SourceLocation where) {
  Value v;
  v.kind_ = Kind::String;
  v.string_ = std::move(s);
  v.location_ = std::move(where);
  return v;
}
Value Value::list(List items, SourceLocation where) {
  Value v;
  v.kind_ = Kind::List;
  v.list_ = std::make_shared<const List>(std::move(items));
  v.location_ = std::move(where);
  return v;
}
Value Value::map(Map entries, SourceLocation where) {
  Value v;
  v.kind_ = Kind::Map;
  v.map_ = std::make_shared<const Map>(std::move(entries));
  v.location_ = std::move(where);
  return v;
}
Value Value::from_vector(const Eigen::VectorXd& x, SourceLocation where) {
  List items;
  items.reserve(static_cast<size_t>(x.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) items.push_back(real(x[i], where));
  return list(std::move(items), std::move(where));
}
Value Value::from_matrix(const Eigen::MatrixXd& m, SourceLocation where) {
  List rows;
  rows.reserve(static_cast<size_t>(m.rows()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(from_vector(m.row(r).transpose(), where));
  return list(std::move(rows), std::move(where));
}

const char* Value::kind_name(Kind kind) {
  switch (kind) {
    case Kind::Null: return "nothing (null)";
    case Kind::Boolean: return "a boolean";
    case Kind::Integer: return "an integer";
    case Kind::Real: return "a real number";
    case Kind::String: return "a string";
    case Kind::List: return "a list";
    case Kind::Map: return "a map";
  }
  return "?";
}

void Value::fail(const std::string& message) const {
  throw ConfigError(location_.str() + ": " + message);
}

bool Value::as_bool() const {
  if (kind_ != Kind::Boolean) fail(std::string("expected a boolean (true/false), got ") + kind_name(kind_));
  return bool_;
}
std::int64_t Value::as_integer() const {
  if (kind_ == Kind::Integer) return integer_;
  if (kind_ == Kind::Real && std::isfinite(real_) && std::floor(real_) == real_ &&
      std::fabs(real_) < 9.0e15)
    return static_cast<std::int64_t>(real_);
  fail(std::string("expected an integer, got ") + kind_name(kind_) +
       (kind_ == Kind::String ? " '" + string_ + "'" : std::string()));
}
double Value::as_real() const {
  if (kind_ == Kind::Real) return real_;
  if (kind_ == Kind::Integer) return static_cast<double>(integer_);
  fail(std::string("expected a real number, got ") + kind_name(kind_) +
       (kind_ == Kind::String ? " '" + string_ + "'" : std::string()));
}
const std::string& Value::as_string() const {
  if (kind_ != Kind::String) fail(std::string("expected a string, got ") + kind_name(kind_));
  return string_;
}
const Value::List& Value::as_list() const {
  if (kind_ != Kind::List) fail(std::string("expected a list, got ") + kind_name(kind_));
  return *list_;
}
const Value::Map& Value::as_map() const {
  if (kind_ != Kind::Map) fail(std::string("expected a map, got ") + kind_name(kind_));
  return *map_;
}
Eigen::VectorXd Value::as_vector() const {
  if (is_number()) return Eigen::VectorXd::Constant(1, as_real());
  if (kind_ != Kind::List) fail(std::string("expected a list of numbers, got ") + kind_name(kind_));
  Eigen::VectorXd out(static_cast<Eigen::Index>(list_->size()));
  for (size_t i = 0; i < list_->size(); ++i) {
    const Value& item = (*list_)[i];
    if (!item.is_number())
      item.fail("element " + std::to_string(i) + ": expected a number, got " + kind_name(item.kind()));
    out[static_cast<Eigen::Index>(i)] = item.as_real();
  }
  return out;
}
Eigen::MatrixXd Value::as_matrix() const {
  if (is_number()) return Eigen::MatrixXd::Constant(1, 1, as_real());
  if (kind_ != Kind::List) fail(std::string("expected a matrix (list of rows), got ") + kind_name(kind_));
  if (list_->empty()) return Eigen::MatrixXd(0, 0);
  const bool rows_given = (*list_)[0].kind() == Kind::List;
  if (!rows_given) return as_vector();  // a column
  const Eigen::Index rows = static_cast<Eigen::Index>(list_->size());
  const Eigen::Index cols = static_cast<Eigen::Index>((*list_)[0].as_list().size());
  Eigen::MatrixXd out(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Value& row = (*list_)[static_cast<size_t>(r)];
    if (row.kind() != Kind::List)
      row.fail("row " + std::to_string(r) + ": expected a list of numbers, got " + kind_name(row.kind()));
    if (static_cast<Eigen::Index>(row.as_list().size()) != cols)
      row.fail("row " + std::to_string(r) + " has " + std::to_string(row.as_list().size()) +
               " entries, row 0 has " + std::to_string(cols) + " (a matrix needs equal-length rows)");
    out.row(r) = row.as_vector().transpose();
  }
  return out;
}
std::vector<std::string> Value::as_string_list() const {
  if (kind_ == Kind::String) return {string_};
  std::vector<std::string> out;
  for (const Value& item : as_list()) out.push_back(item.as_string());
  return out;
}

bool Value::contains(const std::string& key) const { return find(key) != nullptr; }
const Value* Value::find(const std::string& key) const {
  if (kind_ != Kind::Map) return nullptr;
  for (const auto& entry : *map_)
    if (entry.first == key) return &entry.second;
  return nullptr;
}
const Value& Value::at(const std::string& key) const {
  if (kind_ != Kind::Map) fail("expected a map with key '" + key + "', got " + kind_name(kind_));
  const Value* v = find(key);
  if (v == nullptr) fail("missing key '" + key + "'");
  return *v;
}

namespace {
std::string format_real(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  // The shortest of 15..17 significant digits that reads back as the same double (0.95, not
  // 0.94999999999999996), so resolved graphs stay exact and readable.
  std::string out;
  for (int digits = 15; digits <= 17; ++digits) {
    std::ostringstream s;
    s.precision(digits);
    s << x;
    out = s.str();
    if (std::strtod(out.c_str(), nullptr) == x) break;
  }
  if (out.find_first_of(".eE") == std::string::npos) out += ".0";
  return out;
}
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string Value::to_string() const {
  switch (kind_) {
    case Kind::Null: return "null";
    case Kind::Boolean: return bool_ ? "true" : "false";
    case Kind::Integer: return std::to_string(integer_);
    case Kind::Real: return format_real(real_);
    case Kind::String: return quote(string_);
    case Kind::List: {
      std::string out = "[";
      for (size_t i = 0; i < list_->size(); ++i) out += (i ? ", " : "") + (*list_)[i].to_string();
      return out + "]";
    }
    case Kind::Map: {
      std::string out = "{";
      for (size_t i = 0; i < map_->size(); ++i)
        out += (i ? ", " : "") + quote((*map_)[i].first) + ": " + (*map_)[i].second.to_string();
      return out + "}";
    }
  }
  return "?";
}

}  // namespace estgraph
