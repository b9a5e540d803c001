// The RINEX and RTKLIB readers refuse what is not a regular file before reading it (issue 10):
// /dev/zero given as a RINEX file used to hang (and ignore Ctrl-C); a FIFO would block in
// open(); a folder or an endless line must give one message naming the file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "estgraph/error.hpp"
#include "estgraph/navigation/rinex_navigation_reader.hpp"
#include "estgraph/navigation/rinex_observation_reader.hpp"
#include "estgraph/navigation/rtklib_solution_file.hpp"
#include "../support/test_folder.hpp"

using namespace estgraph::navigation;
namespace fs = std::filesystem;

namespace {

fs::path folder() {
  const fs::path dir = estgraph::testing::test_folder("estgraph_reader_input_files");
  return dir;
}

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const estgraph::DataError& e) {
    return e.what();
  }
  return "no error";
}

struct Reader {
  const char* what;
  std::function<void(const std::string&)> read;
};
const Reader kReaders[] = {
    {"the RINEX observation file", [](const std::string& p) { read_rinex_observation(p); }},
    {"the RINEX navigation file", [](const std::string& p) { read_rinex_navigation(p); }},
    {"the RTKLIB solution file", [](const std::string& p) { read_rtklib_solution(p); }},
};

TEST(ReaderInputFiles, CharacterDeviceIsRefusedAtOnce) {
  for (const Reader& r : kReaders)
    EXPECT_EQ(error_of([&] { r.read("/dev/zero"); }),
              std::string("/dev/zero: cannot open ") + r.what + ": it is a character device, not a regular file");
}

TEST(ReaderInputFiles, FolderIsRefused) {
  const std::string dir = folder().string();
  for (const Reader& r : kReaders)
    EXPECT_EQ(error_of([&] { r.read(dir); }), dir + ": cannot open " + r.what + ": it is a folder, not a regular file");
}

TEST(ReaderInputFiles, FifoIsRefusedWithoutOpeningIt) {
  const fs::path fifo = folder() / "pipe.obs";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Should a reader open the FIFO (and block), this writer releases it after a while so that
  // the test fails instead of hanging.
  std::atomic<bool> returned{false};
  std::thread release([&] {
    for (int k = 0; k < 60 && !returned; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (returned) return;
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  });
  const std::string message = error_of([&] { read_rinex_observation(fifo.string()); });
  returned = true;
  release.join();
  fs::remove(fifo);
  EXPECT_EQ(message, fifo.string() + ": cannot open the RINEX observation file: it is a FIFO (named pipe), not a regular file");
}

TEST(ReaderInputFiles, EndlessLineIsAnErrorNamingTheLine) {
  const fs::path path = folder() / "one_line.obs";
  {
    std::ofstream out(path, std::ios::binary);
    out << "     3.04           OBSERVATION DATA    M: Mixed            RINEX VERSION / TYPE\n";
    out << std::string((1u << 20) + 10, 'x');  // no newline
  }
  EXPECT_EQ(error_of([&] { read_rinex_observation(path.string()); }),
            path.string() + ":2: the line is longer than 1048576 bytes (docs/limits.md); is this a text file of the "
                            "expected format?");
  fs::remove(path);
}

TEST(ReaderInputFiles, ControlCharactersInMessagesAreEscaped) {
  const fs::path path = folder() / "control.pos";
  std::ofstream(path, std::ios::binary) << "\x01\x02garbage\x1b[2J\n";
  const std::string message = error_of([&] { read_rtklib_solution(path.string()); });
  EXPECT_EQ(message, path.string() + ":1: expected a '%' column header line naming latitude(deg) or x-ecef(m) before "
                                     "the data (got '\\x01\\x02garbage\\x1B[2J')");
  fs::remove(path);
}

}  // namespace

namespace {

std::string regression(const std::string& name) {
  return std::string(ESTGRAPH_TEST_DATA_DIR) + "/fuzz-regressions/" + name;
}

TEST(ReaderInputFiles, FuzzedNavigationTransmissionTimeOverflow) {
  // Found by fuzz_rinex_navigation: 4.1e15 s overflowed the week count (undefined behaviour).
  const std::string path = regression("rinex_navigation/transmission-time-overflow.nav");
  const std::string message = error_of([&] { read_rinex_navigation(path); });
  EXPECT_NE(message.find(path + ":22: expected a transmission time in seconds of the GPS week in the record of G10 at " +
                         path + ":22 (GPS time out of range: week 2381 + 4.08756e+15 s is more than 10^7 weeks from "
                                "the GPS epoch)"),
            std::string::npos)
      << message;
}

TEST(ReaderInputFiles, FuzzedRtklibSatelliteCountOverflow) {
  // Found by fuzz_rtklib_pos: ns = 2550000000 overflowed an int (undefined behaviour).
  const std::string path = regression("rtklib_pos/quality-overflow.pos");
  EXPECT_EQ(error_of([&] { read_rtklib_solution(path); }),
            path + ":5: expected the quality flag Q and ns (numbers 0..999999) (got '1.0000000 2550000000')");
}

TEST(ReaderInputFiles, RtklibWeekAndQualityOutOfRange) {
  const fs::path path = folder() / "week.pos";
  std::ofstream(path) << "% GPST x-ecef(m) y-ecef(m) z-ecef(m) Q ns\n1e300 5 1 2 3 1 8\n";
  EXPECT_EQ(error_of([&] { read_rtklib_solution(path.string()); }),
            path.string() + ":2: expected a GPST time 'week seconds-of-week' (week 0..999999, seconds 0..604800) (got '1e300 5')");
  std::ofstream(path) << "% GPST x-ecef(m) y-ecef(m) z-ecef(m) Q ns\n2000 5 1 2 3 1e300 8\n";
  EXPECT_EQ(error_of([&] { read_rtklib_solution(path.string()); }),
            path.string() + ":2: expected the quality flag Q and ns (numbers 0..999999) (got '1e300 8')");
  fs::remove(path);
}

}  // namespace
