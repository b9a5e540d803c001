// BufferedTextFile (sink.full_results' CSV writer): text, numbers and runs of cells written in
// place through room()/commit(), read back byte for byte, when the runs are longer than the
// buffer (it grows) and when they cross its end (it is written out first).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "../../plugins/sink/full_results/buffered_text_file.hpp"
#include "../support/test_folder.hpp"

namespace {

std::string read_all(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(BufferedTextFile, RunsLongerThanTheBufferAndAcrossItsEndArriveWhole) {
  const std::filesystem::path path = estgraph::testing::test_folder("estgraph_test_buffered_text_file") / "cells.csv";
  std::string expected;
  {
    estgraph::plugins::full_results::BufferedTextFile out(path, 128);  // the smallest buffer
    for (const std::size_t run : {std::size_t{100}, std::size_t{1000}, std::size_t{7}, std::size_t{5000}, std::size_t{90}}) {
      out.text("run:");
      expected += "run:";
      char* at = out.room(run);
      for (std::size_t i = 0; i < run; ++i) {
        const char c = static_cast<char>('a' + (i * 7 + run) % 26);
        *at++ = c;
        expected += c;
      }
      out.commit(at);
      out.character(',');
      out.number(0.1);
      out.character(',');
      out.number(-std::numeric_limits<double>::quiet_NaN());
      out.character(',');
      out.integer(-42);
      out.character('\n');
      expected += ",0.1,nan,-42\n";
    }
    out.close();
  }
  EXPECT_EQ(read_all(path), expected);
}
