// Bad input to the graph reader, the YAML layer and `--set` gives one clear error, never a crash,
// a hang or all the memory (issue 10): long strings and numbers (once std::regex recursion), an
// alias inside its own anchor, aliases expanding exponentially, deep nesting, files that are not
// regular files or are too large; and the shared input-file and message helpers of sdk/core.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/framework/graph.hpp"
#include "estgraph/framework/graph_validation.hpp"
#include "estgraph/framework/yaml_value.hpp"
#include "estgraph/input_file.hpp"
#include "estgraph/printable_text.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;
using estgraph::Value;

namespace {

std::string yaml_error(const std::string& text) {
  try {
    fw::parse_yaml(text, "limits.yaml");
  } catch (const fw::YamlSyntaxError& e) {
    return e.what();
  }
  return "no error";
}

std::string graph_errors(const std::string& text) {
  fw::Diagnostics d;
  fw::read_graph_text(text, "g.yaml", "/base", d);
  return d.str();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

fs::path work_dir() {
  const fs::path dir = fs::path(ESTGRAPH_TEST_WORK_DIR) / "input_limits";
  fs::create_directories(dir);
  return dir;
}

const std::string kHead = "estgraph: 1\nnodes: { a: source.x }\n";

TEST(InputLimits, LongGraphNameIsAnErrorNotACrash) {
  // Was: SIGSEGV in std::regex_match (one recursion per character).
  const std::string letters(50000, 'a');
  std::string e = graph_errors(kHead + "name: " + letters + "\n");
  EXPECT_TRUE(contains(e, "g.yaml:3:7: error: name 'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa... (50000 bytes in all)': "
                          "50000 characters, at most 128 (it names the results folder)"))
      << e.substr(0, 400);
  e = graph_errors(kHead + "name: " + std::string(50000, '$') + "\n");
  EXPECT_TRUE(contains(e, "expected letters, digits and _ . + -")) << e.substr(0, 400);
  EXPECT_LT(e.size(), 600u) << "the message quotes the whole name";
  // A YAML implicit key has at most 1024 characters; an explicit one ("? key") has no bound.
  e = graph_errors("estgraph: 1\nnodes:\n  ? 9" + letters + "\n  : source.y\n");
  EXPECT_TRUE(contains(e, "node name '9aaaa")) << e.substr(0, 400);
  EXPECT_TRUE(contains(e, "' is not valid: expected letters, digits and '_', not starting with a digit")) << e.substr(0, 400);
  // ".." would name the results folder's parent.
  EXPECT_TRUE(contains(graph_errors(kHead + "name: ..\n"), "name '..' cannot name a results folder"));
}

TEST(InputLimits, IntegerOfTensOfThousandsOfDigitsIsAnErrorNamingKeyAndLine) {
  const std::string digits(30000, '7');
  const std::string e = graph_errors(kHead + "experiment:\n  seed: " + digits + "\n");
  EXPECT_TRUE(contains(e, "g.yaml:4:9: error: YAML error: number too long (30000 characters; at most 128): "
                          "'7777777777777777777777777777777777777777... (30000 bytes in all)' (quote it if it is "
                          "meant as a string) (at 'experiment.seed')"))
      << e.substr(0, 500);
  // The same digits quoted are a string, and a plain word of that length is fine too.
  EXPECT_EQ(fw::parse_yaml("s: '" + digits + "'\n", "q.yaml").at("s").as_string(), digits);
  EXPECT_EQ(fw::parse_yaml("s: x" + digits + "\n", "q.yaml").at("s").kind(), Value::Kind::String);
}

TEST(InputLimits, NumbersOutOfRange) {
  EXPECT_TRUE(contains(yaml_error("a: [1, 1e999]\n"),
                       "limits.yaml:1:8: YAML error: number out of range (a real number is at most about 1.8e308"));
  EXPECT_TRUE(contains(yaml_error("a: 0xFFFFFFFFFFFFFFFFFF\n"),
                       "limits.yaml:1:4: YAML error: number out of range (integers are 64-bit: at most "
                       "9223372036854775807): '0xFFFFFFFFFFFFFFFFFF'"));
  // A decimal integer beyond 64 bits is a real, as YAML reads it; the grammar is unchanged.
  const Value v = fw::parse_yaml("big: 123456789012345678901234\nneg: -12\nplus: +5\ndot: .5\ne: 1E3\n"
                                 "oct: 0o17\nhex: 0xff\nword: 1.2.3\nsign: +\nx: 0x\n",
                                 "n.yaml");
  EXPECT_EQ(v.at("big").kind(), Value::Kind::Real);
  EXPECT_DOUBLE_EQ(v.at("big").as_real(), 1.23456789012345678901234e23);
  EXPECT_EQ(v.at("neg").as_integer(), -12);
  EXPECT_EQ(v.at("plus").as_integer(), 5);
  EXPECT_EQ(v.at("dot").as_real(), 0.5);
  EXPECT_EQ(v.at("e").as_real(), 1000.0);
  EXPECT_EQ(v.at("oct").as_integer(), 15);
  EXPECT_EQ(v.at("hex").as_integer(), 255);
  EXPECT_EQ(v.at("word").kind(), Value::Kind::String);
  EXPECT_EQ(v.at("sign").kind(), Value::Kind::String);
  EXPECT_EQ(v.at("x").kind(), Value::Kind::String);
}

TEST(InputLimits, SetArgumentsWithHugeNumbersOrLengths) {
  fw::Diagnostics d;
  fw::parse_overrides({"kf.q=" + std::string(30000, '9'), "kf.r=" + std::string(200, '1'), "kf.s=[1, 2]"}, d);
  const std::string e = d.str();
  EXPECT_TRUE(contains(e, "--set kf.q=" + std::string(55, '9') + "... (30005 bytes in all): "
                          "error: the argument is 30005 bytes, more than the limit of 4096 (write large values in the "
                          "graph file)"))
      << e.substr(0, 600);
  // The location quotes the argument cut to 100 bytes.
  EXPECT_TRUE(contains(e, "--set kf.r=" + std::string(95, '1') + "... (205 bytes in all): error: the value is not valid "
                          "YAML: YAML error: number too long (200 characters; at most 128)"))
      << e.substr(0, 600);
  EXPECT_EQ(d.error_count(), 2) << e.substr(0, 600);
}

TEST(InputLimits, AliasInsideItsOwnAnchor) {
  // Was: a crash (endless recursion over the cyclic node graph yaml-cpp builds).
  std::string e = yaml_error("a: 1\nloop: &x [1, *x]\n");
  EXPECT_TRUE(contains(e, "limits.yaml:2:7: YAML error: an alias refers to its own anchor (the anchored value at line "
                          "2 contains itself): YAML cannot describe a value that contains itself (at 'loop[1]')"))
      << e;
  e = yaml_error("m: &m\n  k: { deeper: *m }\n");
  EXPECT_TRUE(contains(e, "an alias refers to its own anchor")) << e;
  EXPECT_TRUE(contains(e, "(at 'm.k.deeper')")) << e;
  // In a graph, the same is one error naming the file and line.
  EXPECT_TRUE(contains(graph_errors(kHead + "description: &d [*d]\n"), "g.yaml:3:14: error: YAML error: an alias refers"));
}

TEST(InputLimits, ExponentialAliasesUnderAnUnusedKeyStopQuickly) {
  // "Billion laughs": 10 levels of 10 aliases each = 10^10 values once expanded.
  std::string text = kHead + "unused:\n  l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string previous = "*l" + std::to_string(level - 1);
    text += "  l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + previous;
    text += "]\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string e = graph_errors(text);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(contains(e, "error: YAML error: the document has more than 1000000 values once its aliases are expanded "
                          "(an anchor used by aliases nested in each other grows exponentially) (at 'unused.l"))
      << e;
  EXPECT_LT(seconds, 20.0);
  // A few aliases of a small anchor are fine.
  EXPECT_FALSE(fw::parse_yaml("a: &a [1, 2]\nb: *a\nc: [*a, *a]\n", "ok.yaml").at("c").as_list().empty());
}

TEST(InputLimits, NestingDepth) {
  std::string e = yaml_error(std::string(100, '[') + std::string(100, ']'));
  EXPECT_TRUE(contains(e, "limits.yaml:1:65: YAML error: nesting deeper than 64 levels of lists and maps (at '[0][0]")) << e;
  // Deeper still, yaml-cpp's own parser stops (its message was "bad file").
  e = yaml_error(std::string(5000, '[') + std::string(5000, ']'));
  EXPECT_TRUE(contains(e, "limits.yaml:1:1: YAML syntax error: nesting deeper than 500 levels")) << e;
}

TEST(InputLimits, ScalarAndTextLengths) {
  std::string e = yaml_error("k: " + std::string(70000, 'x') + "\n");
  EXPECT_TRUE(contains(e, "limits.yaml:1:4: YAML error: a scalar of 70000 bytes, more than the limit of 65536 bytes (at 'k')"))
      << e.substr(0, 300);
  e = yaml_error("? " + std::string(70000, 'k') + "\n: 1\n");
  EXPECT_TRUE(contains(e, "limits.yaml:1:3: YAML error: a key of 70000 bytes, more than the limit of 65536 bytes")) << e.substr(0, 300);
  e = yaml_error(std::string((16u << 20) + 1, ' '));
  EXPECT_TRUE(contains(e, "limits.yaml: YAML error: the text is 16777217 bytes, more than the limit of 16777216 bytes")) << e;
}

TEST(InputLimits, GraphFileThatIsNotARegularFileOrTooLarge) {
  fw::Diagnostics d;
  fw::read_graph_file("/dev/zero", d);
  EXPECT_EQ(d.str(), "/dev/zero: error: cannot open the graph file for reading: it is a character device, not a regular file");
  fw::Diagnostics folder;
  fw::read_graph_file(work_dir(), folder);
  EXPECT_TRUE(contains(folder.str(), "cannot open the graph file for reading: it is a folder, not a regular file")) << folder.str();
  const fs::path big = work_dir() / "big.yaml";
  { std::ofstream(big) << "estgraph: 1\n"; }
  fs::resize_file(big, (16u << 20) + 10);  // sparse: cheap
  fw::Diagnostics large;
  fw::read_graph_file(big, large);
  EXPECT_TRUE(contains(large.str(), "cannot open the graph file for reading: it is 16777226 bytes, more than the limit of "
                                    "16777216 bytes (docs/limits.md)"))
      << large.str();
  fs::remove(big);
}

TEST(InputFile, RefusesDevicesFifosFoldersAndMissingFiles) {
  EXPECT_EQ(estgraph::input_file_problem("/dev/zero", 100), "it is a character device, not a regular file");
  EXPECT_EQ(estgraph::input_file_problem(work_dir(), 100), "it is a folder, not a regular file");
  EXPECT_EQ(estgraph::input_file_problem(work_dir() / "missing", 100), "no such file");
  const fs::path fifo = work_dir() / "fifo";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(estgraph::input_file_problem(fifo, 100), "it is a FIFO (named pipe), not a regular file");
  try {
    estgraph::read_regular_input_file(fifo, "the data file");
    FAIL() << "no exception";
  } catch (const estgraph::DataError& e) {
    EXPECT_EQ(std::string(e.what()), fifo.string() + ": cannot open the data file: it is a FIFO (named pipe), not a regular file");
  }
  fs::remove(fifo);
  const fs::path file = work_dir() / "five.txt";
  std::ofstream(file) << "12345";
  EXPECT_EQ(estgraph::input_file_problem(file, 5), "");
  EXPECT_EQ(estgraph::input_file_problem(file, 4), "it is 5 bytes, more than the limit of 4 bytes (docs/limits.md)");
  EXPECT_EQ(estgraph::read_regular_input_file(file, "x"), "12345");
  fs::create_symlink("/dev/zero", work_dir() / "zero_link");
  EXPECT_EQ(estgraph::input_file_problem(work_dir() / "zero_link", 100), "it is a character device, not a regular file");
  fs::remove(work_dir() / "zero_link");
}

TEST(InputFile, BoundedLinesAndByteOrderMark) {
  std::istringstream in("ab\r\n" + std::string(10, 'x') + "\nlast");
  std::string line;
  EXPECT_EQ(estgraph::read_bounded_line(in, line, 5), estgraph::LineRead::Line);
  EXPECT_EQ(line, "ab\r");
  EXPECT_EQ(estgraph::read_bounded_line(in, line, 5), estgraph::LineRead::TooLong);
  std::istringstream tail("last");
  EXPECT_EQ(estgraph::read_bounded_line(tail, line, 5), estgraph::LineRead::Line);
  EXPECT_EQ(line, "last");
  EXPECT_EQ(estgraph::read_bounded_line(tail, line, 5), estgraph::LineRead::EndOfFile);
  std::string text = "\xEF\xBB\xBFtime,x";
  EXPECT_TRUE(estgraph::strip_utf8_bom(text));
  EXPECT_EQ(text, "time,x");
  EXPECT_FALSE(estgraph::strip_utf8_bom(text));
}

TEST(PrintableText, EscapesInvisibleAndCutsLongText) {
  EXPECT_EQ(estgraph::printable_text("\xEF\xBB\xBFtime"), "\\uFEFFtime");
  EXPECT_EQ(estgraph::printable_text("a\tb\r\n\x01\x7f"), "a\\tb\\r\\n\\x01\\x7F");
  EXPECT_EQ(estgraph::printable_text("bad \xFF\xC3 utf8"), "bad \\xFF\\xC3 utf8");
  EXPECT_EQ(estgraph::printable_text("zero\xE2\x80\x8Bwidth"), "zero\\u200Bwidth");
  EXPECT_EQ(estgraph::printable_text("temp_\xC2\xB0" "C \xCE\xB8"), "temp_\xC2\xB0" "C \xCE\xB8");  // printable UTF-8 kept
  EXPECT_EQ(estgraph::printable_text(std::string(300, 'a'), 10), "aaaaaaaaaa... (300 bytes in all)");
}

TEST(SplitLeadingLocation, HandWrittenAndBounded) {
  estgraph::SourceLocation where;
  std::string rest;
  ASSERT_TRUE(fw::split_leading_location("g.yaml:12:5: bad value", where, rest));
  EXPECT_EQ(where.file, "g.yaml");
  EXPECT_EQ(where.line, 12);
  EXPECT_EQ(where.column, 5);
  EXPECT_EQ(rest, "bad value");
  EXPECT_FALSE(fw::split_leading_location("no location here", where, rest));
  EXPECT_FALSE(fw::split_leading_location(" g.yaml:1:2: x", where, rest));
  EXPECT_FALSE(fw::split_leading_location("g.yaml:99999999999999999999:1: x", where, rest));
  // Was std::regex: a long message overflowed the stack.
  ASSERT_TRUE(fw::split_leading_location("f:1:2: " + std::string(200000, 'x'), where, rest));
  EXPECT_EQ(rest.size(), 200000u);
}

}  // namespace
