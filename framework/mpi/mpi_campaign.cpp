// The MPI campaign (mpi_campaign.hpp), built as the module libestgraph_mpi.so that
// start_mpi_campaign() loads only in an MPI job (mpi_campaign_loader.cpp): linking libmpi and its
// dependencies (hwloc, libevent, PMIx) into every estgraph process cost ~2 ms of process start.
#include "estgraph/framework/campaign_distribution.hpp"

#define OMPI_SKIP_MPICXX 1
#include <mpi.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include "estgraph/error.hpp"
#include "estgraph/framework/mpi_launch.hpp"
#include "estgraph/framework/run_outcome_codec.hpp"

namespace estgraph::framework {

namespace {

constexpr int kRequestTag = 1;  // a rank's outcomes of its last batch, asking for the next
constexpr int kReplyTag = 2;    // int32 jobs; none: stop
constexpr int kDoneTag = 3;     // a rank has stopped

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw Error(std::string("MPI: ") + what + " failed: " + std::string(text, static_cast<std::size_t>(length)));
}

/// Sleeps between polls: 20 µs, doubling up to 1 ms while nothing arrives.
class Backoff {
 public:
  void reset() { delay_ = kShortest; }
  void wait() {
    std::this_thread::sleep_for(delay_);
    delay_ = std::min(delay_ * 2, kLongest);
  }

 private:
  static constexpr std::chrono::microseconds kShortest{20}, kLongest{1000};
  std::chrono::microseconds delay_ = kShortest;
};

void wait_for(MPI_Request& request, const char* what) {
  Backoff backoff;
  for (;;) {
    int done = 0;
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), what);
    if (done) return;
    backoff.wait();
  }
}

/// Whether process `pid` of this host has ended (gone, or a zombie not yet reaped).
bool process_ended(long pid) {
  if (::kill(static_cast<pid_t>(pid), 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  std::getline(stat, text);
  const std::size_t close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] == 'Z';
}

struct RankIdentity {
  long pid = 0;
  std::array<char, 64> host{};
};

class MpiCampaign final : public CampaignDistribution {
 public:
  MpiCampaign() {
    // Before MPI_Init, so that every thread started from here on (MPI's own, the runner's)
    // inherits the mask and only the watcher receives the launcher's SIGTERM.
    sigemptyset(&terminate_);
    sigaddset(&terminate_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &terminate_, &previous_mask_);
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
      throw Error("MPI: MPI_Init_thread failed");
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
    if (provided < MPI_THREAD_SERIALIZED) {
      MPI_Finalize();
      throw Error("MPI: the MPI library provides thread level " + std::to_string(provided) +
                  ", estgraph needs MPI_THREAD_SERIALIZED (rank 0 serves the other ranks from a thread of its own)");
    }
    RankIdentity mine;
    mine.pid = static_cast<long>(::getpid());
    ::gethostname(mine.host.data(), mine.host.size() - 1);
    identities_.resize(static_cast<std::size_t>(ranks_));
    check(MPI_Allgather(&mine, sizeof mine, MPI_BYTE, identities_.data(), sizeof mine, MPI_BYTE, MPI_COMM_WORLD),
          "MPI_Allgather of the ranks' processes");
    watcher_ = std::thread([this] { watch_for_termination(); });
  }

  ~MpiCampaign() override {
    stopping_.store(true);
    pthread_kill(watcher_.native_handle(), SIGTERM);
    watcher_.join();
    MPI_Finalize();
    pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
  }

  int rank() const override { return rank_; }
  int ranks() const override { return ranks_; }

  std::vector<std::string> gather_problems(const std::string& mine) override {
    const int length = static_cast<int>(mine.size());
    std::vector<int> lengths(static_cast<std::size_t>(ranks_)), offsets(static_cast<std::size_t>(ranks_));
    check(MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
    int total = 0;
    for (int r = 0; r < ranks_; ++r) {
      offsets[static_cast<std::size_t>(r)] = total;
      total += lengths[static_cast<std::size_t>(r)];
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    check(MPI_Allgatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
                         MPI_COMM_WORLD),
          "MPI_Allgatherv");
    std::vector<std::string> problems;
    for (int r = 0; r < ranks_; ++r)
      problems.push_back(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                                    static_cast<std::size_t>(lengths[static_cast<std::size_t>(r)])));
    return problems;
  }

  std::string broadcast(const std::string& text) override {
    long long size = static_cast<long long>(text.size());
    check(MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(size), '\0');
    if (size > 0) check(MPI_Bcast(out.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
    return out;
  }

  void serve(const Coordinator& coordinator) override {
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      coordinator_ = &coordinator;
    }
    struct Unset {
      MpiCampaign* self;
      ~Unset() {
        std::lock_guard<std::mutex> lock(self->state_mutex_);
        self->coordinator_ = nullptr;
      }
    } unset{this};
    std::string buffer;
    std::exception_ptr failure;
    Backoff backoff;
    for (int done = 0; done < ranks_ - 1;) {
      int arrived = 0;
      MPI_Status status;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
      if (!arrived) {
        backoff.wait();
        continue;
      }
      backoff.reset();
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      buffer.resize(static_cast<std::size_t>(count));
      const int from = status.MPI_SOURCE;
      check(MPI_Recv(buffer.data(), count, MPI_CHAR, from, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
            "MPI_Recv");
      if (status.MPI_TAG == kDoneTag) {
        ++done;
        continue;
      }
      // A failure here must not leave the rank waiting for its reply: it is kept, every rank
      // is told to stop, and it is thrown once they all have.
      std::vector<int> jobs;
      if (!failure) try {
          std::vector<IsolatedRunOutcome> outcomes;
          bool every_run_ended = false;
          if (!decode_run_outcomes(buffer, outcomes, &every_run_ended) || !every_run_ended)
            throw Error("MPI rank " + std::to_string(from) + " sent a malformed report of its runs (" +
                        std::to_string(count) + " bytes)");
          {
            std::lock_guard<std::mutex> lock(state_mutex_);
            std::vector<int>& given = in_flight_[from];
            for (const IsolatedRunOutcome& o : outcomes)
              given.erase(std::remove(given.begin(), given.end(), o.job), given.end());
          }
          coordinator.take_outcomes(from, outcomes);
          jobs = coordinator.next_jobs();
          std::lock_guard<std::mutex> lock(state_mutex_);
          std::vector<int>& given = in_flight_[from];
          given.insert(given.end(), jobs.begin(), jobs.end());
        } catch (...) {
          failure = std::current_exception();
          jobs.clear();
        }
      check(MPI_Send(jobs.data(), static_cast<int>(jobs.size()), MPI_INT, from, kReplyTag, MPI_COMM_WORLD), "MPI_Send");
    }
    if (failure) std::rethrow_exception(failure);
  }

  std::vector<int> exchange(const std::string& outcomes) override {
    std::lock_guard<std::mutex> lock(exchange_mutex_);
    MPI_Request request;
    check(MPI_Isend(outcomes.data(), static_cast<int>(outcomes.size()), MPI_CHAR, 0, kRequestTag, MPI_COMM_WORLD,
                    &request),
          "MPI_Isend");
    wait_for(request, "sending a report to rank 0");
    Backoff backoff;
    MPI_Status status;
    for (;;) {
      int arrived = 0;
      check(MPI_Iprobe(0, kReplyTag, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
      if (arrived) break;
      backoff.wait();
    }
    int count = 0;
    MPI_Get_count(&status, MPI_INT, &count);
    std::vector<int> jobs(static_cast<std::size_t>(count));
    check(MPI_Recv(jobs.data(), count, MPI_INT, 0, kReplyTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    return jobs;
  }

  void finished() override {
    std::lock_guard<std::mutex> lock(exchange_mutex_);
    MPI_Request request;
    check(MPI_Isend(nullptr, 0, MPI_CHAR, 0, kDoneTag, MPI_COMM_WORLD, &request), "MPI_Isend");
    wait_for(request, "telling rank 0 this rank is done");
  }

 private:
  void watch_for_termination() {
    int signal = 0;
    while (sigwait(&terminate_, &signal) != 0) {
    }
    if (stopping_.load()) return;
    if (rank_ != 0) {  // rank 0 reports; give it the time to see which rank ended first
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      _exit(143);
    }
    const std::string message = "error: " + termination_message() + "\n";
    ssize_t ignored = ::write(STDERR_FILENO, message.data(), message.size());
    (void)ignored;
    _exit(1);
  }

  std::string termination_message() {
    std::vector<int> dead;
    for (int r = 1; r < ranks_; ++r) {
      const RankIdentity& other = identities_[static_cast<std::size_t>(r)];
      if (std::strcmp(other.host.data(), identities_[0].host.data()) == 0 && process_ended(other.pid)) dead.push_back(r);
    }
    std::string text;
    if (dead.empty()) {
      text = "the MPI launcher is ending the job (SIGTERM): a rank died (on another host), or the job was cancelled; "
             "the launcher's message names the rank";
    } else {
      for (std::size_t i = 0; i < dead.size(); ++i) {
        const RankIdentity& who = identities_[static_cast<std::size_t>(dead[i])];
        text += (i == 0 ? "MPI rank " : (i + 1 == dead.size() ? " and rank " : ", rank ")) + std::to_string(dead[i]) +
                " (pid " + std::to_string(who.pid) + ")";
      }
      text += " died during the campaign, and the MPI launcher is ending the job";
    }
    // Bounded: a thread stuck while holding the lock must not keep this process from ending.
    std::unique_lock<std::mutex> lock(state_mutex_, std::defer_lock);
    for (int attempt = 0; attempt < 50 && !lock.try_lock(); ++attempt)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (lock.owns_lock() && coordinator_ != nullptr && coordinator_->lost_runs) text += coordinator_->lost_runs(in_flight_);
    return text;
  }

  int rank_ = 0, ranks_ = 1;
  sigset_t terminate_, previous_mask_;
  std::vector<RankIdentity> identities_;
  std::thread watcher_;
  std::atomic<bool> stopping_{false};
  std::mutex exchange_mutex_;  // other ranks: one thread at a time talks to rank 0
  std::mutex state_mutex_;     // rank 0: in_flight_ and coordinator_, read by the watcher
  const Coordinator* coordinator_ = nullptr;
  std::map<int, std::vector<int>> in_flight_;  // rank -> jobs given and not yet reported
};

}  // namespace

}  // namespace estgraph::framework

/// The module's one entry point (mpi_campaign_loader.cpp): a new MPI campaign, owned by the
/// caller. Throws estgraph::Error as the MpiCampaign constructor does.
extern "C" __attribute__((visibility("default"))) estgraph::framework::CampaignDistribution*
estgraph_mpi_start_campaign() {
  return new estgraph::framework::MpiCampaign();
}
