#include "estgraph/framework/file_hash.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <xxhash.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#ifdef ESTGRAPH_XXHASH_DISPATCH
// The x86 entry points of a libxxhash built with DISPATCH=1 (Debian's): they choose SSE2,
// AVX2 or AVX-512 at run time, where the plain ones are compiled for the baseline (SSE2).
#include <xxh_x86dispatch.h>
#endif

#include "estgraph/error.hpp"

namespace estgraph::framework {

namespace {

constexpr std::uint64_t kFnv1aPrime = 1099511628211ull;

/// A thread's read buffer and XXH3 state, made for its first file and reused for the others: a
/// fresh 128 KiB buffer per file would be a fresh mapping (malloc's mmap threshold) whose pages
/// fault in again every time.
class HashingBuffers {
 public:
  HashingBuffers() : bytes_(new char[kFileHashReadBytes]), xxh3_(XXH3_createState()) {
    if (xxh3_ == nullptr) throw std::bad_alloc();
  }
  ~HashingBuffers() { XXH3_freeState(xxh3_); }
  HashingBuffers(const HashingBuffers&) = delete;
  HashingBuffers& operator=(const HashingBuffers&) = delete;

  char* bytes() { return bytes_.get(); }
  XXH3_state_t* xxh3() { return xxh3_; }

 private:
  std::unique_ptr<char[]> bytes_;
  XXH3_state_t* xxh3_;
};

HashingBuffers& thread_buffers() {
  thread_local HashingBuffers buffers;
  return buffers;
}

/// Passes the file's contents to `consume(data, size)` piece by piece, in order.
template <class Consume>
void read_in_pieces(const std::filesystem::path& file, char* buffer, Consume&& consume) {
  // O_NONBLOCK: a FIFO put in the place of a listed file must not make the host wait.
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw Error("cannot read " + file.string() + ": " + std::strerror(errno));
  for (;;) {
    const ssize_t n = ::read(fd, buffer, kFileHashReadBytes);
    if (n > 0) {
      consume(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      break;
    } else if (errno != EINTR) {
      const int error = errno;
      ::close(fd);
      throw Error("cannot read " + file.string() + ": " + std::strerror(error));
    }
  }
  ::close(fd);
}

}  // namespace

std::uint64_t fnv1a_64(const char* data, std::size_t size, std::uint64_t hash) {
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(data[i]);
    hash *= kFnv1aPrime;
  }
  return hash;
}

std::uint64_t file_hash(const std::filesystem::path& file, FileHash kind) {
  HashingBuffers& buffers = thread_buffers();
  if (kind == FileHash::fnv1a_64) {
    std::uint64_t hash = kFnv1aOffsetBasis;
    read_in_pieces(file, buffers.bytes(), [&](const char* data, std::size_t size) { hash = fnv1a_64(data, size, hash); });
    return hash;
  }
  XXH3_state_t* state = buffers.xxh3();
  XXH3_64bits_reset(state);
  read_in_pieces(file, buffers.bytes(), [&](const char* data, std::size_t size) { XXH3_64bits_update(state, data, size); });
  return XXH3_64bits_digest(state);
}

}  // namespace estgraph::framework
