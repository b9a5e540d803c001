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

/// The thread's XXH3 state, made for its first file and reused: its layout is libxxhash's
/// (XXH3_createState), so it cannot live on the stack without pinning the library's version.
XXH3_state_t* thread_xxh3_state() {
  thread_local const std::unique_ptr<XXH3_state_t, XXH_errorcode (*)(XXH3_state_t*)> state(XXH3_createState(),
                                                                                          XXH3_freeState);
  if (!state) throw std::bad_alloc();
  return state.get();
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
  // On the stack, not the heap: under the run heap (run_heap.hpp) a request this large is served
  // from the arena after consolidating the small blocks the run freed, which cost ~40
  // instructions per epoch of a 20 000-epoch run (callgrind, malloc_consolidate).
  alignas(64) char buffer[kFileHashReadBytes];
  if (kind == FileHash::fnv1a_64) {
    std::uint64_t hash = kFnv1aOffsetBasis;
    read_in_pieces(file, buffer, [&](const char* data, std::size_t size) { hash = fnv1a_64(data, size, hash); });
    return hash;
  }
  XXH3_state_t* state = thread_xxh3_state();
  XXH3_64bits_reset(state);
  read_in_pieces(file, buffer, [&](const char* data, std::size_t size) { XXH3_64bits_update(state, data, size); });
  return XXH3_64bits_digest(state);
}

}  // namespace estgraph::framework
