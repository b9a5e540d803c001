#include "estgraph/framework/yaml_writer.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace estgraph::framework {

namespace {

bool plain_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}
bool plain_inner(char c) { return plain_start(c) || c == '.' || c == '/' || c == '+' || c == '-'; }

/// True if YAML::Emitter writes `text` plain in any context: it does for these characters
/// (none ends a scalar, starts a comment or an indicator), except for the null words.
bool plain_by_construction(std::string_view text) {
  if (text.empty()) return false;
  const char first = text[0];
  const bool signed_number = first == '-' && text.size() > 1 && ((text[1] >= '0' && text[1] <= '9') || text[1] == '.');
  if (!plain_start(first) && !signed_number) return false;
  for (std::size_t i = 1; i < text.size(); ++i)
    if (!plain_inner(text[i])) return false;
  return text != "null" && text != "Null" && text != "NULL";
}

bool printable_ascii(std::string_view text) {
  for (char c : text)
    if (c < 0x20 || c > 0x7e) return false;
  return true;
}

/// What YAML::Emitter writes for `text` as a value in a block (flow = false) or flow collection.
std::string emitter_scalar(std::string_view text, bool flow, bool double_quoted) {
  YAML::Emitter e;
  if (flow) e << YAML::Flow << YAML::BeginSeq;
  if (double_quoted) e << YAML::DoubleQuoted;
  e << std::string(text);
  if (flow) e << YAML::EndSeq;
  std::string out = e.c_str();
  if (flow) out = out.substr(1, out.size() - 2);  // "[scalar]"
  return out;
}

}  // namespace

bool YamlWriter::in_flow() const {
  return !stack_.empty() && (stack_.back().kind == Kind::FlowMap || stack_.back().kind == Kind::FlowSequence);
}

// The column of the entries of the innermost block collection: every enclosing block collection
// indents by 2, the top-level map by 0.
static std::string indentation(std::size_t block_depth) { return std::string(2 * (block_depth - 1), ' '); }

void YamlWriter::before_scalar() {
  if (stack_.empty()) {
    if (!out_.empty()) throw std::logic_error("YamlWriter: a second top-level node");
    return;
  }
  Level& level = stack_.back();
  switch (level.kind) {
    case Kind::BlockMap:
      if (!level.awaiting_value) throw std::logic_error("YamlWriter: a value without a key");
      out_ += ' ';
      level.awaiting_value = false;
      break;
    case Kind::BlockSequence:
      if (!out_.empty()) out_ += '\n' + indentation(stack_.size());
      out_ += "- ";
      ++level.items;
      break;
    case Kind::FlowMap:
      if (!level.awaiting_value) throw std::logic_error("YamlWriter: a value without a key");
      out_ += ": ";
      level.awaiting_value = false;
      break;
    case Kind::FlowSequence:
      if (level.items++ > 0) out_ += ", ";
      break;
  }
}

void YamlWriter::begin(Kind block, Kind flow) { before_collection(in_flow() ? flow : block); }

void YamlWriter::before_collection(Kind kind) {
  if (kind == Kind::FlowMap || kind == Kind::FlowSequence) {
    before_scalar();
    out_ += kind == Kind::FlowMap ? '{' : '[';
    stack_.push_back({kind});
    return;
  }
  if (!stack_.empty()) {
    Level& level = stack_.back();
    if (level.kind != Kind::BlockMap || !level.awaiting_value)
      throw std::logic_error("YamlWriter: a block collection is only written as the document or as a map value");
    level.awaiting_value = false;
  }
  stack_.push_back({kind});
}

void YamlWriter::begin_map() { begin(Kind::BlockMap, Kind::FlowMap); }
void YamlWriter::begin_sequence() { begin(Kind::BlockSequence, Kind::FlowSequence); }
void YamlWriter::begin_flow_map() { before_collection(Kind::FlowMap); }
void YamlWriter::begin_flow_sequence() { before_collection(Kind::FlowSequence); }

void YamlWriter::end_map() { end(); }
void YamlWriter::end_sequence() { end(); }

void YamlWriter::end() {
  if (stack_.empty()) throw std::logic_error("YamlWriter: end without begin");
  const Level level = stack_.back();
  stack_.pop_back();
  switch (level.kind) {
    case Kind::FlowMap: out_ += '}'; break;
    case Kind::FlowSequence: out_ += ']'; break;
    case Kind::BlockMap:
    case Kind::BlockSequence:
      if (level.items == 0) {  // YAML::Emitter writes an empty block collection in flow form
        const char* empty = level.kind == Kind::BlockMap ? "{}" : "[]";
        out_ += stack_.empty() ? std::string(empty) : '\n' + indentation(stack_.size() + 1) + empty;
      }
      break;
  }
}

void YamlWriter::key(std::string_view text) {
  if (stack_.empty() || (stack_.back().kind != Kind::BlockMap && stack_.back().kind != Kind::FlowMap) ||
      stack_.back().awaiting_value)
    throw std::logic_error("YamlWriter: a key outside a map or after a key");
  Level& level = stack_.back();
  const bool flow = level.kind == Kind::FlowMap;
  if (flow) {
    if (level.items > 0) out_ += ", ";
  } else if (!out_.empty()) {
    out_ += '\n' + indentation(stack_.size());
  }
  ++level.items;
  level.awaiting_value = true;
  if (plain_by_construction(text)) {
    out_ += text;
  } else {  // as YAML::Emitter writes this key: "<key>: x"
    YAML::Emitter e;
    if (flow) e << YAML::Flow;
    e << YAML::BeginMap << YAML::Key << std::string(text) << YAML::Value << "x" << YAML::EndMap;
    std::string written = e.c_str();
    if (flow) written = written.substr(1, written.size() - 2);  // "{<key>: x}"
    out_ += written.substr(0, written.size() - 3);
  }
  if (!flow) out_ += ':';
}

void YamlWriter::write_scalar(std::string_view text, bool double_quoted_form) {
  const bool flow = in_flow();
  before_scalar();
  if (!double_quoted_form && plain_by_construction(text)) {
    out_ += text;
  } else if (double_quoted_form && printable_ascii(text)) {
    out_ += '"';
    for (char c : text) {
      if (c == '"' || c == '\\') out_ += '\\';
      out_ += c;
    }
    out_ += '"';
  } else {
    out_ += emitter_scalar(text, flow, double_quoted_form);
  }
}

void YamlWriter::plain(std::string_view text) { write_scalar(text, false); }
void YamlWriter::double_quoted(std::string_view text) { write_scalar(text, true); }

void YamlWriter::null() {
  before_scalar();
  out_ += '~';
}

}  // namespace estgraph::framework
