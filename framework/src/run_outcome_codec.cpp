#include "estgraph/framework/run_outcome_codec.hpp"

#include <cstdint>
#include <cstring>
#include <optional>

namespace estgraph::framework {

namespace {

constexpr char kJobStarted = 'J';   // int32 job
constexpr char kNodeStarted = 'N';  // int32 node
constexpr char kCompleted = 'R';    // metrics, warnings, counters, profile (flag byte, then RunProfile)
constexpr char kThrew = 'F';        // int32 run, string node, string message
constexpr char kDied = 'D';         // int32 node, string message

void put_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
void put_i32(std::string& out, std::int32_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
void put_string(std::string& out, const std::string& s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}
void put_double(std::string& out, double v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

class Reader {
 public:
  explicit Reader(const std::string& data) : data_(data) {}
  bool done() const { return at_ >= data_.size(); }
  bool get(void* out, std::size_t size) {
    if (data_.size() - at_ < size) return false;
    std::memcpy(out, data_.data() + at_, size);
    at_ += size;
    return true;
  }
  bool get_string(std::string& out) {
    std::uint32_t size = 0;
    if (!get(&size, sizeof size) || data_.size() - at_ < size) return false;
    out.assign(data_, at_, size);
    at_ += size;
    return true;
  }

 private:
  const std::string& data_;
  std::size_t at_ = 0;
};

void put_numbers(std::string& out, const std::map<std::string, double>& numbers) {
  put_u32(out, static_cast<std::uint32_t>(numbers.size()));
  for (const auto& [name, value] : numbers) {
    put_string(out, name);
    put_double(out, value);
  }
}

bool get_numbers(Reader& in, std::map<std::string, double>& numbers) {
  std::uint32_t count = 0;
  if (!in.get(&count, sizeof count)) return false;
  for (std::uint32_t i = 0; i < count; ++i) {
    std::string name;
    double value = 0;
    if (!in.get_string(name) || !in.get(&value, sizeof value)) return false;
    numbers.emplace(std::move(name), value);
  }
  return true;
}

bool get_profile(Reader& in, std::optional<RunProfile>& profile) {
  char present = 0;
  if (!in.get(&present, 1)) return false;
  if (present == 0) return true;
  RunProfile p;
  std::uint32_t count = 0;
  if (!in.get(&p.run_seconds, sizeof p.run_seconds) || !in.get(&count, sizeof count)) return false;
  for (std::uint32_t i = 0; i < count; ++i) {
    ProfileSample sample;
    std::int32_t node = -1;
    std::int64_t calls = 0;
    if (!in.get(&node, sizeof node) || !in.get_string(sample.phase) || !in.get(&calls, sizeof calls) ||
        !in.get(&sample.seconds, sizeof sample.seconds))
      return false;
    sample.node = node;
    sample.calls = calls;
    p.samples.push_back(std::move(sample));
  }
  profile = std::move(p);
  return true;
}

std::string tagged_int(char tag, int value) {
  std::string frame(1, tag);
  put_i32(frame, value);
  return frame;
}

}  // namespace

std::string encode_run_started(int job) { return tagged_int(kJobStarted, job); }
std::string encode_node_started(int node) { return tagged_int(kNodeStarted, node); }

std::string encode_run_completed(const Metrics& metrics, const RunReporter& reporter) {
  std::string out(1, kCompleted);
  put_numbers(out, metrics);
  put_u32(out, static_cast<std::uint32_t>(reporter.warnings().size()));
  for (const auto& [node, message] : reporter.warnings()) {
    put_string(out, node);
    put_string(out, message);
  }
  put_numbers(out, reporter.counters());
  const std::optional<RunProfile>& profile = reporter.profile();
  out += profile ? '\1' : '\0';
  if (profile) {
    put_double(out, profile->run_seconds);
    put_u32(out, static_cast<std::uint32_t>(profile->samples.size()));
    for (const ProfileSample& sample : profile->samples) {
      put_i32(out, sample.node);
      put_string(out, sample.phase);
      const std::int64_t calls = sample.calls;
      out.append(reinterpret_cast<const char*>(&calls), sizeof calls);
      put_double(out, sample.seconds);
    }
  }
  return out;
}

std::string encode_run_threw(int run, const std::string& node, const std::string& message) {
  std::string out = tagged_int(kThrew, run);
  put_string(out, node);
  put_string(out, message);
  return out;
}

std::string encode_run_died(int node, const std::string& message) {
  std::string out = tagged_int(kDied, node);
  put_string(out, message);
  return out;
}

std::string encode_run_outcome(const IsolatedRunOutcome& outcome) {
  std::string out = encode_run_started(outcome.job);
  switch (outcome.status) {
    case IsolatedRunOutcome::Status::Completed: {
      RunReporter reporter;
      reporter.restore(outcome.warnings, outcome.counters);
      if (outcome.profile) reporter.keep_profile(*outcome.profile);
      return out + encode_run_completed(outcome.metrics, reporter);
    }
    case IsolatedRunOutcome::Status::Threw: return out + encode_run_threw(outcome.error_run, outcome.error_node, outcome.message);
    case IsolatedRunOutcome::Status::Died: break;
  }
  return out + encode_run_died(outcome.last_node, outcome.message);
}

bool decode_run_outcomes(const std::string& data, std::vector<IsolatedRunOutcome>& outcomes, bool* every_run_ended) {
  Reader in(data);
  bool started = false;  // a 'J' frame of this stream came first
  bool ended = true;     // the last run's end frame came
  bool all_ended = true;  // every earlier run's did
  if (every_run_ended != nullptr) *every_run_ended = false;
  while (!in.done()) {
    char tag = 0;
    in.get(&tag, 1);
    if (tag == kJobStarted) {
      std::int32_t job = -1;
      if (!in.get(&job, sizeof job)) return false;
      all_ended = all_ended && ended;
      outcomes.emplace_back().job = job;
      started = true;
      ended = false;
      continue;
    }
    if (!started) return false;
    IsolatedRunOutcome& outcome = outcomes.back();
    if (tag == kNodeStarted) {
      std::int32_t node = -1;
      if (!in.get(&node, sizeof node)) return false;
      outcome.last_node = node;
    } else if (tag == kCompleted) {
      std::uint32_t count = 0;
      if (!get_numbers(in, outcome.metrics) || !in.get(&count, sizeof count)) return false;
      for (std::uint32_t i = 0; i < count; ++i) {
        std::pair<std::string, std::string> w;
        if (!in.get_string(w.first) || !in.get_string(w.second)) return false;
        outcome.warnings.push_back(std::move(w));
      }
      if (!get_numbers(in, outcome.counters) || !get_profile(in, outcome.profile)) return false;
      outcome.status = IsolatedRunOutcome::Status::Completed;
    } else if (tag == kThrew) {
      std::int32_t run = -1;
      if (!in.get(&run, sizeof run) || !in.get_string(outcome.error_node) || !in.get_string(outcome.message))
        return false;
      outcome.error_run = run;
      outcome.status = IsolatedRunOutcome::Status::Threw;
    } else if (tag == kDied) {
      std::int32_t node = -1;
      if (!in.get(&node, sizeof node) || !in.get_string(outcome.message)) return false;
      outcome.last_node = node;
      outcome.status = IsolatedRunOutcome::Status::Died;
    } else {
      return false;
    }
    if (tag != kNodeStarted) ended = true;
  }
  if (every_run_ended != nullptr) *every_run_ended = all_ended && ended;
  return true;
}

}  // namespace estgraph::framework
