#include "estgraph/framework/input_file_check.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace estgraph::framework {

std::string input_file_problem(int stat_errno, std::uint32_t mode, int open_errno) {
  if (stat_errno == ENOENT) return "does not exist";
  if (stat_errno == ENOTDIR) return "does not exist (a component of the path is not a folder)";
  if (stat_errno == EACCES) return "cannot be reached (permission denied on one of its folders)";
  if (stat_errno != 0) return std::string("cannot be examined (") + std::strerror(stat_errno) + ")";
  if (S_ISDIR(mode)) return "is a folder, not a file";
  if (S_ISCHR(mode)) return "is a character device, not a regular file";
  if (S_ISBLK(mode)) return "is a block device, not a regular file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  if (!S_ISREG(mode)) return "is not a regular file";
  if (open_errno != 0) return std::string("is not readable (") + std::strerror(open_errno) + ")";
  return "";
}

std::string input_file_problem(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return input_file_problem(errno, 0, 0);
  int open_errno = 0;
  if (S_ISREG(st.st_mode)) {
    // O_NONBLOCK: should the file be swapped for a FIFO between stat and open, open must not wait.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
      open_errno = errno;
    else
      ::close(fd);
  }
  return input_file_problem(0, st.st_mode, open_errno);
}

}  // namespace estgraph::framework
