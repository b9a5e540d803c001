#pragma once
/// \file test_folder.hpp
/// A scratch folder of the running test's own, under the system's temporary folder:
/// `<prefix>/<Suite>.<Test>`. ctest runs each test case as its own process, two at a time (-j2),
/// so a folder shared by a test program's cases let two of them write the same file name at
/// once (a flaky ScenarioFile test read the other case's bad.yaml); per case, the name is also
/// the same from one run to the next, so nothing accumulates.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace estgraph::testing {

inline std::filesystem::path test_folder(const std::string& prefix) {
  std::string name = "no-test";
  if (const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info())
    name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';  // parameterised tests: "Instance/Suite.Name/3"
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / prefix / name;
  std::filesystem::create_directories(folder);
  return folder;
}

}  // namespace estgraph::testing
