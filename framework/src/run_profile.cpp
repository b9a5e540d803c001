#include "estgraph/framework/run_profile.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <utility>

#include "estgraph/error.hpp"

namespace estgraph::framework {

namespace {

constexpr std::size_t kMaxPhaseName = 64;

bool valid_phase_name(const char* name) {
  if (name == nullptr) return false;
  const std::size_t length = std::strlen(name);
  if (length == 0 || length > kMaxPhaseName) return false;
  for (const char* c = name; *c != '\0'; ++c)
    if (*c < 0x20 || *c > 0x7e || *c == '/' || *c == ',' || *c == '"') return false;
  return true;
}

std::string quoted_name(const char* name) {
  if (name == nullptr) return "a null pointer";
  std::string out = "'";
  for (const char* c = name; *c != '\0' && out.size() < 80; ++c) {
    if (*c >= 0x20 && *c <= 0x7e) {
      out += *c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(*c));
      out += escaped;
    }
  }
  return out + "'";
}

// Linear interpolation between order statistics (numpy's default, Hyndman & Fan type 7).
double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = p * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(position);
  if (below + 1 >= values.size()) return values.back();
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[below + 1] - values[below]);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string number(double v, const char* format = "%.9g") {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

}  // namespace

RunProfiler::RunProfiler() { entries_.reserve(64); }
RunProfiler::~RunProfiler() = default;

double RunProfiler::now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int RunProfiler::find_or_add(int node, int parent, const char* name) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (e.node != node || e.parent != parent) continue;
    if (name == nullptr ? e.name.empty() : e.name == name) return static_cast<int>(i);
  }
  Entry& e = entries_.emplace_back();
  e.node = node;
  e.parent = parent;
  if (name != nullptr) e.name = name;
  return static_cast<int>(entries_.size() - 1);
}

int RunProfiler::begin_phase(const char* name) noexcept {
  if (current_ < 0) return -1;
  if (!valid_phase_name(name)) {
    if (invalid_.empty()) invalid_ = quoted_name(name);
    return -1;
  }
  try {
    const int entry = find_or_add(entries_[static_cast<std::size_t>(current_)].node, current_, name);
    current_ = entry;
    return entry;
  } catch (...) {  // no memory for a new entry: the phase goes unrecorded
    return -1;
  }
}

void RunProfiler::end_phase(int token, double seconds) noexcept {
  if (token < 0 || static_cast<std::size_t>(token) >= entries_.size()) return;
  Entry& e = entries_[static_cast<std::size_t>(token)];
  ++e.calls;
  e.seconds += seconds;
  if (token == current_) current_ = e.parent;
}

RunProfile RunProfiler::finish(double run_seconds) const {
  RunProfile profile;
  profile.run_seconds = run_seconds;
  std::vector<std::string> paths(entries_.size());
  profile.samples.reserve(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (e.parent >= 0) {
      const std::string& parent = paths[static_cast<std::size_t>(e.parent)];
      paths[i] = parent.empty() ? e.name : parent + "/" + e.name;
    }
    profile.samples.push_back(ProfileSample{e.node, paths[i], e.calls, e.seconds});
  }
  return profile;
}

RunProfiler::NodeCall::NodeCall(RunProfiler* profiler, int node) : profiler_(profiler) {
  if (profiler_ == nullptr) return;
  entry_ = profiler_->find_or_add(node, -1, nullptr);
  profiler_->current_ = entry_;
  previous_ = bind_thread_phase_recorder(profiler_);
  start_ = now();
}

RunProfiler::NodeCall::~NodeCall() {
  if (profiler_ == nullptr) return;
  profiler_->current_ = -1;
  bind_thread_phase_recorder(previous_);
}

void RunProfiler::NodeCall::end() {
  if (profiler_ == nullptr) return;
  const double seconds = now() - start_;
  RunProfiler& p = *profiler_;
  Entry& e = p.entries_[static_cast<std::size_t>(entry_)];
  ++e.calls;
  e.seconds += seconds;
  p.current_ = -1;
  bind_thread_phase_recorder(previous_);
  profiler_ = nullptr;
  if (!p.invalid_.empty())
    throw PluginError("PhaseTimer: phase name " + p.invalid_ +
                      " is not valid (1 to 64 printable ASCII characters without '/', ',' or '\"'; "
                      "estgraph/phase_timer.hpp)");
}

std::vector<ProfileRow> summarize_profiles(const std::vector<RunProfile>& runs, const std::vector<std::string>& names,
                                           const std::vector<std::string>& plugins) {
  // Keys (node, phase) in the order first seen; a node's rank is its first call's.
  std::map<std::pair<int, std::string>, std::size_t> index;
  std::vector<std::pair<int, std::string>> keys;
  std::map<int, std::size_t> node_rank;
  for (const RunProfile& run : runs)
    for (const ProfileSample& s : run.samples) {
      node_rank.try_emplace(s.node, node_rank.size());
      if (index.try_emplace({s.node, s.phase}, keys.size()).second) keys.emplace_back(s.node, s.phase);
    }
  std::vector<std::size_t> order(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const std::size_t ra = node_rank[keys[a].first], rb = node_rank[keys[b].first];
    if (ra != rb) return ra < rb;
    return keys[a].second.empty() && !keys[b].second.empty();  // the node's call first
  });

  const std::size_t R = runs.size();
  std::vector<std::vector<double>> per_run(keys.size(), std::vector<double>(R, 0.0));
  std::vector<std::int64_t> calls(keys.size(), 0);
  std::vector<double> run_time(R, 0.0), host_time(R, 0.0);
  double total_run = 0.0;
  for (std::size_t r = 0; r < R; ++r) {
    run_time[r] = runs[r].run_seconds;
    host_time[r] = runs[r].run_seconds;
    total_run += runs[r].run_seconds;
    for (const ProfileSample& s : runs[r].samples) {
      const std::size_t k = index[{s.node, s.phase}];
      per_run[k][r] += s.seconds;
      calls[k] += s.calls;
      if (s.phase.empty()) host_time[r] -= s.seconds;
    }
  }
  auto row_of = [&](std::string node, std::string plugin, std::string phase, int depth, std::int64_t n,
                    const std::vector<double>& values) {
    ProfileRow row;
    row.node = std::move(node);
    row.plugin = std::move(plugin);
    row.phase = std::move(phase);
    row.depth = depth;
    row.calls = n;
    for (double v : values) row.total_seconds += v;
    row.median_seconds = percentile(values, 0.5);
    row.p90_seconds = percentile(values, 0.9);
    row.share = total_run > 0.0 ? row.total_seconds / total_run : 0.0;
    return row;
  };
  std::vector<ProfileRow> rows;
  rows.reserve(keys.size() + 2);
  for (std::size_t k : order) {
    const auto& [node, phase] = keys[k];
    const std::size_t i = static_cast<std::size_t>(node);
    const int depth = phase.empty() ? 0 : 1 + static_cast<int>(std::count(phase.begin(), phase.end(), '/'));
    rows.push_back(row_of(i < names.size() ? names[i] : std::to_string(node), i < plugins.size() ? plugins[i] : "",
                          phase, depth, calls[k], per_run[k]));
  }
  const std::int64_t run_count = static_cast<std::int64_t>(R);
  rows.push_back(row_of("(host)", "", "", 0, run_count, host_time));
  rows.push_back(row_of("(run)", "", "", 0, run_count, run_time));
  return rows;
}

std::string profile_csv(const std::vector<ProfileRow>& rows) {
  std::string out = "node,plugin,phase,depth,calls,total_s,median_run_s,p90_run_s,share_of_run\n";
  for (const ProfileRow& r : rows) {
    out += csv_field(r.node) + "," + csv_field(r.plugin) + "," + csv_field(r.phase) + "," + std::to_string(r.depth) +
           "," + std::to_string(r.calls) + "," + number(r.total_seconds) + "," + number(r.median_seconds) + "," +
           number(r.p90_seconds) + "," + number(r.share, "%.6f") + "\n";
  }
  return out;
}

std::string profile_table(const std::vector<ProfileRow>& rows, int runs) {
  std::vector<std::string> labels;
  std::size_t width = 12;
  for (const ProfileRow& r : rows) {
    std::string label(static_cast<std::size_t>(2 * r.depth), ' ');
    if (r.depth == 0) {
      label += r.node + (r.plugin.empty() ? std::string() : " (" + r.plugin + ")");
    } else {
      const std::size_t slash = r.phase.rfind('/');
      label += slash == std::string::npos ? r.phase : r.phase.substr(slash + 1);
    }
    width = std::max(width, label.size());
    labels.push_back(std::move(label));
  }
  std::string out = "run profile over " + std::to_string(runs) + " run" + (runs == 1 ? "" : "s") +
                    " (per run: median, p90; share of the runs' time; all in profile.csv):\n";
  char line[512];
  std::snprintf(line, sizeof line, "  %-*s %11s %11s %7s\n", static_cast<int>(width), "node / phase", "median ms",
                "p90 ms", "share");
  out += line;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ProfileRow& r = rows[i];
    std::snprintf(line, sizeof line, "  %-*s %11.3f %11.3f %6.1f%%\n", static_cast<int>(width), labels[i].c_str(),
                  r.median_seconds * 1e3, r.p90_seconds * 1e3, r.share * 100.0);
    out += line;
  }
  return out;
}

}  // namespace estgraph::framework
