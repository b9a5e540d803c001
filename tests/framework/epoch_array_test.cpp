// estgraph::EpochArray (sdk epoch_array.hpp): the contiguous per-epoch storage of FilterResult
// and SmootherResult. Entries must not overlap, storage must be reused when it fits, copies
// must be deep, and shapes may vary per entry.
#include <gtest/gtest.h>

#include <cstdint>

#include "estgraph/epoch_array.hpp"

namespace {

using estgraph::EpochMatrices;
using estgraph::EpochVectors;

TEST(EpochArray, UniformEntriesAreDistinctColumnMajorMatrices) {
  EpochMatrices a;
  a.resize(5, 3, 2);
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a.value_count(), 30u);
  for (std::size_t t = 0; t < a.size(); ++t) {
    ASSERT_EQ(a[t].rows(), 3);
    ASSERT_EQ(a[t].cols(), 2);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) a[t](i, j) = 100.0 * static_cast<double>(t) + 10 * j + i;
  }
  for (std::size_t t = 0; t < a.size(); ++t) EXPECT_EQ(a[t](2, 1), 100.0 * static_cast<double>(t) + 12);
  EXPECT_EQ(a.data()[7], 101.0);  // entry 1, (1, 0): column-major, entry after entry
  EXPECT_EQ(a.back()(0, 0), 400.0);
}

TEST(EpochArray, ResizeReusesStorageThatFits) {
  EpochVectors a;
  a.resize(100, 4);
  const double* block = a.data();
  a.resize(100, 4);
  EXPECT_EQ(a.data(), block);
  a.resize(50, 4);  // smaller: the same block
  EXPECT_EQ(a.data(), block);
  EXPECT_EQ(a.size(), 50u);
  a.resize(1000, 4);  // larger: a new one
  EXPECT_EQ(a.size(), 1000u);
  EXPECT_EQ(a[999].size(), 4);
}

TEST(EpochArray, PerEntryShapes) {
  EpochMatrices s;
  const auto m = [](std::size_t t) { return static_cast<Eigen::Index>(t % 3); };  // 0, 1, 2, 0, ...
  s.resize_each(7, m, m);
  EXPECT_EQ(s.value_count(), 0u + 1 + 4 + 0 + 1 + 4 + 0);
  for (std::size_t t = 0; t < s.size(); ++t) {
    ASSERT_EQ(s[t].rows(), m(t));
    s[t].setConstant(static_cast<double>(t));
  }
  EXPECT_EQ(s[5](1, 1), 5.0);
  EXPECT_EQ(s[4](0, 0), 4.0);
  EXPECT_EQ(s[2](0, 0), 2.0);
}

TEST(EpochArray, CopiesAreDeepAndCompareByValue) {
  EpochVectors a{Eigen::VectorXd::Constant(2, 1.0), Eigen::VectorXd::Constant(3, 2.0)};
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].size(), 3);
  EpochVectors b = a;
  EXPECT_TRUE(b == a);
  EXPECT_NE(b.data(), a.data());
  b[1](2) = -1.0;
  EXPECT_EQ(a[1](2), 2.0);
  EXPECT_TRUE(b != a);
  EpochVectors c = std::move(b);
  EXPECT_EQ(c[1](2), -1.0);
  EXPECT_FALSE(EpochVectors{Eigen::VectorXd::Constant(2, 1.0)} == a);  // fewer entries
}

TEST(EpochArray, PushBackSwitchesToPerEntryShapesKeepingValues) {
  EpochMatrices a;
  a.push_back(Eigen::MatrixXd::Constant(2, 2, 1.0));
  a.push_back(Eigen::MatrixXd::Constant(2, 2, 2.0));
  a.push_back(Eigen::MatrixXd::Constant(0, 0, 0.0));  // m_t = 0
  a.push_back(Eigen::MatrixXd::Constant(1, 3, 4.0));
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[1](1, 1), 2.0);
  EXPECT_EQ(a[2].size(), 0);
  EXPECT_EQ(a[3].cols(), 3);
  EXPECT_EQ(a[3](0, 2), 4.0);
  EXPECT_EQ(a[0](0, 0), 1.0);
  Eigen::Index values = 0;  // range-for visits every entry with its own shape
  for (const auto entry : a) values += entry.size();
  EXPECT_EQ(values, 4 + 4 + 0 + 3);
}

TEST(EpochArray, LargeBlocksStartOnAHugePageBoundary) {
  EpochMatrices a;
  a.resize(20000, 4, 4);  // 2.56 MB: at least one 2 MiB huge page
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a.data()) % (std::uintptr_t{2} << 20), 0u);
  a[19999].setOnes();  // the whole block is usable
  EXPECT_EQ(a[19999](3, 3), 1.0);
}

}  // namespace
