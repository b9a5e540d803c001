#pragma once
/// \file yaml_writer.hpp
/// A YAML writer for the files the host writes (resolved.yaml) that gives the same text as
/// yaml-cpp's YAML::Emitter with default settings for the subset the host uses: block maps and
/// sequences, flow sequences and maps inside them, plain and double-quoted scalars, null.
///
/// Why not YAML::Emitter itself: it decides whether a scalar may be written plain by running
/// its regular expressions over every character, ~36 000 instructions per 20-character
/// scalar; resolved.yaml of a 5-node graph took 2.8 M instructions, a fifth of the whole fixed
/// cost of `estgraph run` (docs/performance.md). This writer decides for the scalars that are
/// plain by construction (identifiers, plugin names, numbers: [A-Za-z0-9_] then [A-Za-z0-9_./+-])
/// and for double-quoted printable ASCII itself, and hands any other scalar to YAML::Emitter, so
/// that the text stays identical to what yaml-cpp writes (tests/framework/yaml_writer_test.cpp
/// replays the same events through both). The same text matters: --resume compares the
/// resolved.yaml of a campaign written by an earlier estgraph with the one it would write now.

#include <string>
#include <string_view>
#include <vector>

namespace estgraph::framework {

class YamlWriter {
 public:
  /// A block map or sequence; inside a flow collection, a flow one (as YAML::Emitter does).
  void begin_map();
  void end_map();
  void begin_sequence();
  void end_sequence();
  /// A flow ("[a, b]", "{a: 1}") collection.
  void begin_flow_sequence();
  void begin_flow_map();
  void end_flow_sequence() { end(); }
  void end_flow_map() { end(); }

  /// A map key (written as YAML::Emitter writes a key scalar: plain when it can be).
  void key(std::string_view text);
  /// A scalar value, plain when it can be (YAML::Emitter's default), else double quoted.
  void plain(std::string_view text);
  /// A double-quoted scalar value (YAML::DoubleQuoted).
  void double_quoted(std::string_view text);
  /// "~" (YAML::Null).
  void null();

  /// The document so far, without a final newline (as YAML::Emitter::c_str()).
  const std::string& text() const { return out_; }

 private:
  enum class Kind { BlockMap, BlockSequence, FlowMap, FlowSequence };
  struct Level {
    Kind kind;
    int items = 0;             // entries written (map: keys)
    bool awaiting_value = false;  // map: a key was written
  };

  bool in_flow() const;
  void begin(Kind block, Kind flow);
  void end();
  void before_scalar();
  void before_collection(Kind kind);
  void write_scalar(std::string_view text, bool double_quoted_form);

  std::string out_;
  std::vector<Level> stack_;
};

}  // namespace estgraph::framework
