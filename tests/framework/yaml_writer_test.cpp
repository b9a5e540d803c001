// YamlWriter (yaml_writer.hpp) against its reference, yaml-cpp's YAML::Emitter: the same events
// replayed through both must give the same text, for the structures resolved.yaml uses and for
// scalars that must be quoted (the writer hands those to YAML::Emitter, so this also checks
// that the hand-over puts them in the right place).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "estgraph/framework/yaml_writer.hpp"

namespace fw = estgraph::framework;

namespace {

enum class Op { BeginMap, EndMap, BeginSeq, EndSeq, BeginFlowSeq, BeginFlowMap, Key, Plain, Quoted, Null };
struct Event {
  Op op;
  std::string text;
};

std::string through_emitter(const std::vector<Event>& events) {
  YAML::Emitter e;
  for (const Event& ev : events) {
    switch (ev.op) {
      case Op::BeginMap: e << YAML::BeginMap; break;
      case Op::EndMap: e << YAML::EndMap; break;
      case Op::BeginSeq: e << YAML::BeginSeq; break;
      case Op::EndSeq: e << YAML::EndSeq; break;
      case Op::BeginFlowSeq: e << YAML::Flow << YAML::BeginSeq; break;
      case Op::BeginFlowMap: e << YAML::Flow << YAML::BeginMap; break;
      case Op::Key: e << YAML::Key << ev.text << YAML::Value; break;
      case Op::Plain: e << ev.text; break;
      case Op::Quoted: e << YAML::DoubleQuoted << ev.text; break;
      case Op::Null: e << YAML::Null; break;
    }
  }
  EXPECT_TRUE(e.good()) << e.GetLastError();
  return e.c_str();
}

std::string through_writer(const std::vector<Event>& events) {
  fw::YamlWriter w;
  for (const Event& ev : events) {
    switch (ev.op) {
      case Op::BeginMap: w.begin_map(); break;
      case Op::EndMap: w.end_map(); break;
      case Op::BeginSeq: w.begin_sequence(); break;
      case Op::EndSeq: w.end_sequence(); break;
      case Op::BeginFlowSeq: w.begin_flow_sequence(); break;
      case Op::BeginFlowMap: w.begin_flow_map(); break;
      case Op::Key: w.key(ev.text); break;
      case Op::Plain: w.plain(ev.text); break;
      case Op::Quoted: w.double_quoted(ev.text); break;
      case Op::Null: w.null(); break;
    }
  }
  return w.text();
}

Event begin_map() { return {Op::BeginMap, {}}; }
Event end_map() { return {Op::EndMap, {}}; }
Event begin_seq() { return {Op::BeginSeq, {}}; }
Event end_seq() { return {Op::EndSeq, {}}; }
Event flow_seq() { return {Op::BeginFlowSeq, {}}; }
Event flow_map() { return {Op::BeginFlowMap, {}}; }
Event key(std::string k) { return {Op::Key, std::move(k)}; }
Event plain(std::string s) { return {Op::Plain, std::move(s)}; }
Event quoted(std::string s) { return {Op::Quoted, std::move(s)}; }
Event null() { return {Op::Null, {}}; }

// Scalars that yaml-cpp writes plain and ones it must quote, ASCII and not.
const std::vector<std::string> kScalars = {
    "a", "filter.ukf", "sink.summary_metrics", "12", "-5", "-1.5e-05", "1e+300", "0.10000000000000001", "true",
    "yes", "", "null", "Null", "NULL", "~", "-", "-x", "a,b", "x: y", "x:y", " s", "s ", "#c", "a #c", "[x]",
    "{x}", "&a", "*a", "!t", "|", ">", "'q'", "\"q\"", "%p", "@a", "`b", "?", "a\tb", "line\nbreak", "back\\slash",
    "é", "naïve path/ü.csv", "\x7f", "\x01", "C:\\data\\x.csv", "/abs/path with space/f.yaml"};

}  // namespace

TEST(YamlWriter, ResolvedYamlShapedDocumentIsYamlCppsText) {
  const std::vector<Event> events = {
      begin_map(), key("estgraph"), plain("1"), key("name"), quoted("range \"bearing\" demo"),
      key("graph_file"), quoted("/work/configs/x.yaml"), key("overrides"), begin_seq(), quoted("filter.alpha=0.5"),
      quoted("runs=3"), end_seq(), key("experiment"), begin_map(), key("mode"), plain("monte_carlo"), key("runs"),
      plain("3"), key("sweep"), begin_map(), key("parameter"), plain("filter.alpha"), key("values"), flow_seq(),
      plain("0.001"), plain("1"), end_seq(), end_map(), key("run_seeds"), flow_seq(), plain("18446744073709551615"),
      plain("42"), end_seq(), key("node_seeds"), quoted("Random::derive(run_seed, Random::hash(node name))"),
      end_map(), key("nodes"), begin_map(), key("data"), begin_map(), key("plugin"),
      plain("source.csv_measurements"), key("inputs"), flow_seq(), end_seq(), key("params"), begin_map(),
      key("path"), quoted("track.csv"), key("columns"), flow_seq(), quoted("range"), quoted("bearing"), end_seq(),
      key("matrix"), flow_seq(), flow_seq(), plain("1"), plain("0"), end_seq(), flow_seq(), plain("0"), plain("1"),
      end_seq(), end_seq(), key("map"), flow_map(), key("file"), quoted("a.csv"), key("nested"), flow_map(),
      key("x"), null(), end_map(), key("list"), flow_seq(), flow_map(), end_map(), flow_seq(), end_seq(), end_seq(),
      end_map(), key("nothing"), null(), key("flag"), plain("false"), end_map(), end_map(), key("filter"),
      begin_map(), key("plugin"), plain("filter.ukf"), key("inputs"), flow_seq(), plain("model"), end_seq(),
      key("params"), begin_map(), end_map(), end_map(), end_map(), end_map()};
  EXPECT_EQ(through_writer(events), through_emitter(events));
}

TEST(YamlWriter, EveryScalarInEveryPositionIsYamlCppsText) {
  for (const std::string& s : kScalars) {
    for (const bool as_quoted : {false, true}) {
      const Event value = as_quoted ? quoted(s) : plain(s);
      const std::vector<Event> events = {begin_map(), key("block"), value, key("in_flow"), flow_seq(), plain("1"),
                                         value, value, end_seq(), key("in_flow_map"), flow_map(), key("k"), value,
                                         end_map(), key("in_block_sequence"), begin_seq(), value, end_seq(),
                                         key("z"), plain("1"), end_map()};
      EXPECT_EQ(through_writer(events), through_emitter(events)) << "scalar [" << s << "], quoted " << as_quoted;
    }
    if (s.empty() || s.find('\n') != std::string::npos) continue;  // yaml-cpp writes those keys as "? " keys
    const std::vector<Event> keys = {begin_map(), key(s), plain("1"), key("in_flow"), flow_map(), key(s), plain("2"),
                                     end_map(), key("nested"), begin_map(), key(s), plain("3"), end_map(), end_map()};
    EXPECT_EQ(through_writer(keys), through_emitter(keys)) << "key [" << s << "]";
  }
}

TEST(YamlWriter, EmptyCollectionsAreYamlCppsText) {
  const std::vector<Event> events = {begin_map(), key("empty_map"), begin_map(), end_map(), key("empty_seq"),
                                     begin_seq(), end_seq(), key("empty_flow"), flow_seq(), end_seq(),
                                     key("deep"), begin_map(), key("params"), begin_map(), end_map(), end_map(),
                                     end_map()};
  EXPECT_EQ(through_writer(events), through_emitter(events));
  EXPECT_EQ(through_writer({begin_map(), end_map()}), through_emitter({begin_map(), end_map()}));
}

TEST(YamlWriter, MisuseIsALogicError) {
  fw::YamlWriter w;
  w.begin_map();
  EXPECT_THROW(w.plain("value without a key"), std::logic_error);
  fw::YamlWriter unbalanced;
  EXPECT_THROW(unbalanced.end_map(), std::logic_error);
  fw::YamlWriter nested;
  nested.begin_sequence();
  EXPECT_THROW(nested.begin_map(), std::logic_error);  // a block map inside a block sequence: unsupported
}
