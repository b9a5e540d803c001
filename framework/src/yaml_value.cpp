#include "estgraph/framework/yaml_value.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "estgraph/error.hpp"
#include "estgraph/input_file.hpp"
#include "estgraph/printable_text.hpp"

namespace estgraph::framework {

YamlSyntaxError::YamlSyntaxError(SourceLocation where, const std::string& message)
    : ConfigError(where.str() + ": " + message), location_(std::move(where)), message_(message) {}
YamlSyntaxError::~YamlSyntaxError() = default;

namespace {

SourceLocation location_of(const YAML::Mark& mark, const std::string& file) {
  // yaml-cpp marks are 0-based; a null mark (-1) means "unknown".
  SourceLocation where;
  where.file = file;
  if (mark.line >= 0) where.line = mark.line + 1;
  if (mark.column >= 0) where.column = mark.column + 1;
  return where;
}

// The number grammar of the YAML 1.2 core schema, checked by hand: std::regex recurses once per
// character and overflows the stack on a scalar of a few thousand digits.
bool is_digit(char c, int base) {
  if (base == 8) return c >= '0' && c <= '7';
  if (base == 16) return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
  return c >= '0' && c <= '9';
}
// Index after the digits of `base` starting at `i`.
std::size_t skip_digits(const std::string& s, std::size_t i, int base) {
  while (i < s.size() && is_digit(s[i], base)) ++i;
  return i;
}

enum class NumberSyntax { None, Decimal, Octal, Hexadecimal, Real };

NumberSyntax number_syntax(const std::string& s) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'o' || s[1] == 'x')) {
    const int base = s[1] == 'o' ? 8 : 16;
    if (skip_digits(s, 2, base) == s.size()) return base == 8 ? NumberSyntax::Octal : NumberSyntax::Hexadecimal;
    return NumberSyntax::None;
  }
  // [-+]? ( \.[0-9]+ | [0-9]+ (\.[0-9]*)? ) ([eE][-+]?[0-9]+)?
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
  const std::size_t integer_end = skip_digits(s, i, 10);
  bool real = false;
  std::size_t end = integer_end;
  if (end < s.size() && s[end] == '.') {
    const std::size_t fraction_end = skip_digits(s, end + 1, 10);
    if (integer_end == i && fraction_end == end + 1) return NumberSyntax::None;  // "." or "-."
    end = fraction_end;
    real = true;
  } else if (integer_end == i) {
    return NumberSyntax::None;
  }
  if (end < s.size() && (s[end] == 'e' || s[end] == 'E')) {
    std::size_t k = end + 1;
    if (k < s.size() && (s[k] == '-' || s[k] == '+')) ++k;
    const std::size_t exponent_end = skip_digits(s, k, 10);
    if (exponent_end == k) return NumberSyntax::None;
    end = exponent_end;
    real = true;
  }
  if (end != s.size()) return NumberSyntax::None;
  return real ? NumberSyntax::Real : NumberSyntax::Decimal;
}

bool is_one_of(const std::string& s, std::initializer_list<const char*> words) {
  for (const char* w : words)
    if (s == w) return true;
  return false;
}

[[noreturn]] void number_error(const SourceLocation& where, const std::string& s, const std::string& problem) {
  throw YamlSyntaxError(where, "YAML error: number " + problem + ": '" + printable_text(s, 40) +
                                   "' (quote it if it is meant as a string)");
}

/// Counts the values of one document while it is converted, so that aliases expanding
/// exponentially ("billion laughs") or into themselves stop with an error instead of taking all
/// memory or the stack. Every value counts, also under keys the graph never reads.
class Converter {
 public:
  explicit Converter(const std::string& file) : file_(file) {}

  Value convert(const YAML::Node& node) {
    const SourceLocation where = location_of(node.Mark(), file_);
    if (++values_ > kMaxYamlValues)
      fail(where, "the document has more than " + std::to_string(kMaxYamlValues) +
                      " values once its aliases are expanded (an anchor used by aliases nested in each "
                      "other grows exponentially)");
    if (node.IsSequence() || node.IsMap()) {
      for (const YAML::Node& ancestor : ancestors_)
        if (ancestor.is(node))
          fail(where, "an alias refers to its own anchor (the anchored value at line " + std::to_string(where.line) +
                          " contains itself): YAML cannot describe a value that contains itself");
      if (ancestors_.size() >= kMaxYamlDepth)
        fail(where, "nesting deeper than " + std::to_string(kMaxYamlDepth) + " levels of lists and maps");
    }
    switch (node.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null:
        return Value::null(where);
      case YAML::NodeType::Scalar: {
        const std::string& text = node.Scalar();
        if (text.size() > kMaxYamlScalarBytes)
          fail(where, "a scalar of " + std::to_string(text.size()) + " bytes, more than the limit of " +
                          std::to_string(kMaxYamlScalarBytes) + " bytes");
        const std::string& tag = node.Tag();
        // "!" marks a quoted (non-plain) scalar; "!!str" forces a string.
        if (tag == "!" || tag == "tag:yaml.org,2002:str") return Value::string(text, where);
        try {
          return typed_scalar(text, where);
        } catch (const YamlSyntaxError& e) {
          throw YamlSyntaxError(e.location(), e.message() + in_key());
        }
      }
      case YAML::NodeType::Sequence: {
        ancestors_.push_back(node);
        Value::List items;
        items.reserve(std::min<std::size_t>(node.size(), kMaxYamlValues));
        std::size_t index = 0;
        for (const YAML::Node& item : node) {
          path_.push_back("[" + std::to_string(index++) + "]");
          items.push_back(convert(item));
          path_.pop_back();
        }
        ancestors_.pop_back();
        return Value::list(std::move(items), where);
      }
      case YAML::NodeType::Map: {
        ancestors_.push_back(node);
        Value::Map entries;
        std::unordered_set<std::string> keys;
        for (auto it = node.begin(); it != node.end(); ++it) {
          const SourceLocation key_where = location_of(it->first.Mark(), file_);
          if (!it->first.IsScalar())
            throw YamlSyntaxError(key_where, std::string("YAML error: map keys must be plain names, got a ") +
                                                 (it->first.IsSequence() ? "list" : "map"));
          const std::string& key = it->first.Scalar();
          if (key.size() > kMaxYamlScalarBytes)
            fail(key_where, "a key of " + std::to_string(key.size()) + " bytes, more than the limit of " +
                                std::to_string(kMaxYamlScalarBytes) + " bytes");
          if (!keys.insert(key).second)
            for (const auto& existing : entries)
              if (existing.first == key)
                throw YamlSyntaxError(key_where, "YAML error: duplicate key '" + printable_text(key) +
                                                     "' (first given at " + existing.second.location().str() + ")");
          path_.push_back(path_.empty() ? key : "." + key);
          Value value = convert(it->second);
          path_.pop_back();
          // An empty value (`key:`) has no mark of its own in yaml-cpp: point at its key.
          // yaml-cpp marks it at the next token, often on the following line.
          if (value.is_null() && value.location().line != key_where.line) value = Value::null(key_where);
          entries.emplace_back(key, std::move(value));
        }
        ancestors_.pop_back();
        return Value::map(std::move(entries), where);
      }
    }
    return Value();
  }

 private:
  std::string in_key() const {
    if (path_.empty()) return "";
    std::string key;
    for (const std::string& part : path_) key += part;
    return " (at '" + printable_text(key, 120) + "')";
  }
  [[noreturn]] void fail(const SourceLocation& where, const std::string& message) const {
    throw YamlSyntaxError(where, "YAML error: " + message + in_key());
  }

  const std::string& file_;
  std::size_t values_ = 0;
  std::vector<YAML::Node> ancestors_;  // the lists and maps enclosing the current value
  std::vector<std::string> path_;      // their keys / indices, for messages
};

}  // namespace

Value typed_scalar(const std::string& s, SourceLocation where) {
  if (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL") return Value::null(std::move(where));
  if (s == "true" || s == "True" || s == "TRUE") return Value::boolean(true, std::move(where));
  if (s == "false" || s == "False" || s == "FALSE") return Value::boolean(false, std::move(where));
  if (is_one_of(s, {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"}))
    return Value::real(std::numeric_limits<double>::infinity(), std::move(where));
  if (is_one_of(s, {"-.inf", "-.Inf", "-.INF"})) return Value::real(-std::numeric_limits<double>::infinity(), std::move(where));
  if (is_one_of(s, {".nan", ".NaN", ".NAN"})) return Value::real(std::numeric_limits<double>::quiet_NaN(), std::move(where));
  const NumberSyntax syntax = number_syntax(s);
  if (syntax == NumberSyntax::None) return Value::string(s, std::move(where));
  if (s.size() > kMaxYamlNumberLength)
    number_error(where, s, "too long (" + std::to_string(s.size()) + " characters; at most " +
                               std::to_string(kMaxYamlNumberLength) + ")");
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (syntax != NumberSyntax::Real) {
    int base = 10;
    if (syntax == NumberSyntax::Octal || syntax == NumberSyntax::Hexadecimal) {
      base = syntax == NumberSyntax::Octal ? 8 : 16;
      begin += 2;
    } else if (*begin == '+') {
      ++begin;
    }
    std::int64_t i = 0;
    const auto result = std::from_chars(begin, end, i, base);
    if (result.ec == std::errc() && result.ptr == end) return Value::integer(i, std::move(where));
    // A decimal integer beyond 64 bits is still a number (a real), as YAML reads it.
    if (syntax != NumberSyntax::Decimal)
      number_error(where, s, "out of range (integers are 64-bit: at most " +
                                 std::to_string(std::numeric_limits<std::int64_t>::max()) + ")");
    begin = s.data();
  }
  if (*begin == '+') ++begin;
  double x = 0.0;
  const auto result = std::from_chars(begin, end, x);
  if (result.ec == std::errc::result_out_of_range)
    number_error(where, s, "out of range (a real number is at most about 1.8e308 in size and, unless 0, at least "
                           "about 2.2e-308)");
  if (result.ec != std::errc() || result.ptr != end) return Value::string(s, std::move(where));
  return Value::real(x, std::move(where));
}

Value parse_yaml(const std::string& text, const std::string& file) {
  if (text.size() > kMaxConfigFileBytes)
    throw YamlSyntaxError(SourceLocation{file, 0, 0},
                          "YAML error: the text is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                              std::to_string(kMaxConfigFileBytes) + " bytes (docs/limits.md)");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw YamlSyntaxError(location_of(e.mark, file), "YAML syntax error: nesting deeper than " +
                                                         std::to_string(e.depth()) + " levels");
  } catch (const YAML::Exception& e) {
    throw YamlSyntaxError(location_of(e.mark, file), "YAML syntax error: " + e.msg);
  }
  try {
    return Converter(file).convert(root);
  } catch (const YAML::Exception& e) {
    throw YamlSyntaxError(location_of(e.mark, file), "YAML error: " + e.msg);
  }
}

Value read_yaml_file(const std::filesystem::path& path, std::string* text) {
  std::string content;
  try {
    content = read_regular_input_file(path, "the YAML file", kMaxConfigFileBytes);
  } catch (const DataError& e) {
    throw ConfigError(e.what());
  }
  Value value = parse_yaml(content, path.string());
  if (text != nullptr) *text = std::move(content);
  return value;
}

}  // namespace estgraph::framework
