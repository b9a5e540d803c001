#include "estgraph/framework/run_journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>

#include "estgraph/error.hpp"
#include "estgraph/framework/percent_escape.hpp"
#include "estgraph/framework/results_folder.hpp"

namespace estgraph::framework {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHeader = "estgraph-journal 1";
/// The tag of a line's file hashes (run_journal.hpp); FNV-1a lines have none.
constexpr const char* kXxh3Tag = "xxh3";

std::string hex64(std::uint64_t v) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016" PRIx64, v);
  return buffer;
}

std::optional<std::uint64_t> parse_hex64(const std::string& text) {
  if (text.size() != 16 || text.find_first_not_of("0123456789abcdef") != std::string::npos) return std::nullopt;
  return std::strtoull(text.c_str(), nullptr, 16);
}

std::uint64_t bits_of(double x) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

double double_of(std::uint64_t bits) {
  double x = 0;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// The journal's field separator and line ends cannot appear in a field.
constexpr std::string_view kEscaped = "\t\n\r";
std::string encode(const std::string& field) { return percent_encode(field, kEscaped); }
std::optional<std::string> decode(const std::string& field) { return percent_decode(field, kEscaped); }

class LineWriter {
 public:
  void field(const std::string& text) {
    if (!line_.empty()) line_ += '\t';
    line_ += encode(text);
  }
  void number(std::uint64_t v) { field(std::to_string(v)); }
  void bits(double x) { field(hex64(bits_of(x))); }
  std::string finish() const { return line_ + "\t#" + hex64(fnv1a_64(line_.data(), line_.size())) + "\n"; }

 private:
  std::string line_;
};

class LineReader {
 public:
  explicit LineReader(std::vector<std::string> fields) : fields_(std::move(fields)) {}
  bool done() const { return at_ == fields_.size(); }
  /// The next field as written (not decoded), "" at the end.
  const std::string& peek() const {
    static const std::string none;
    return at_ < fields_.size() ? fields_[at_] : none;
  }
  std::optional<std::string> text() {
    if (at_ >= fields_.size()) return std::nullopt;
    return decode(fields_[at_++]);
  }
  std::optional<std::uint64_t> number() {
    const std::optional<std::string> t = text();
    if (!t || t->empty() || t->size() > 19 || t->find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    return std::stoull(*t);
  }
  std::optional<std::uint64_t> hex() {
    const std::optional<std::string> t = text();
    return t ? parse_hex64(*t) : std::nullopt;
  }

 private:
  std::vector<std::string> fields_;
  std::size_t at_ = 0;
};

void put_numbers(LineWriter& w, const std::map<std::string, double>& numbers) {
  w.number(numbers.size());
  for (const auto& [name, value] : numbers) {
    w.field(name);
    w.bits(value);
  }
}

bool get_numbers(LineReader& r, std::map<std::string, double>& numbers) {
  const std::optional<std::uint64_t> count = r.number();
  if (!count) return false;
  for (std::uint64_t i = 0; i < *count; ++i) {
    const std::optional<std::string> name = r.text();
    const std::optional<std::uint64_t> bits = r.hex();
    if (!name || !bits) return false;
    numbers[*name] = double_of(*bits);
  }
  return true;
}

/// A tag is a lower-case word; the field in its place on an FNV-1a line is a number.
bool is_hash_tag(const std::string& field) {
  return !field.empty() && field[0] >= 'a' && field[0] <= 'z' &&
         field.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") == std::string::npos;
}

/// The record of a line's payload; nullopt with `why` ("is not a journal record", "hashes its
/// files with 'x', ...") if the line cannot be used.
std::optional<JournalRecord> parse_record(const std::string& payload, std::string& why) {
  why = "is not a journal record";
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t tab = payload.find('\t', start);
    fields.push_back(payload.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  LineReader r(std::move(fields));
  JournalRecord record;
  const std::optional<std::string> kind = r.text();
  if (!kind || (*kind != "R" && *kind != "F")) return std::nullopt;
  record.failed = *kind == "F";
  const std::optional<std::uint64_t> job = r.number();
  if (!job || *job > static_cast<std::uint64_t>(INT32_MAX)) return std::nullopt;
  record.job = static_cast<int>(*job);
  record.files_hashed_with = FileHash::fnv1a_64;
  if (is_hash_tag(r.peek())) {
    const std::string tag = *r.text();
    if (tag != kXxh3Tag) {
      why = "hashes its files with '" + tag + "', which this estgraph does not know";
      return std::nullopt;
    }
    record.files_hashed_with = FileHash::xxh3_64;
  }
  const std::optional<std::uint64_t> files = r.number();
  if (!files) return std::nullopt;
  for (std::uint64_t i = 0; i < *files; ++i) {
    JournalFile f;
    const std::optional<std::string> name = r.text();
    const std::optional<std::uint64_t> size = r.number();
    const std::optional<std::uint64_t> hash = r.hex();
    if (!name || !size || !hash) return std::nullopt;
    record.files.push_back(JournalFile{*name, *size, *hash});
  }
  if (!get_numbers(r, record.metrics)) return std::nullopt;
  const std::optional<std::uint64_t> warnings = r.number();
  if (!warnings) return std::nullopt;
  for (std::uint64_t i = 0; i < *warnings; ++i) {
    const std::optional<std::string> node = r.text(), message = r.text();
    if (!node || !message) return std::nullopt;
    record.warnings.emplace_back(*node, *message);
  }
  if (!get_numbers(r, record.counters)) return std::nullopt;
  if (record.failed) {
    const std::optional<std::string> node = r.text(), plugin = r.text(), message = r.text();
    if (!node || !plugin || !message) return std::nullopt;
    record.node = *node;
    record.plugin = *plugin;
    record.message = *message;
  }
  if (!r.done()) return std::nullopt;
  return record;
}

void write_all(int fd, const std::string& data, const fs::path& file) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error("cannot append to " + file.string() + ": " + std::strerror(n < 0 ? errno : EIO));
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

std::string journal_text(const std::vector<JournalRecord>& records) {
  std::string text = std::string(kHeader) + "\n";
  for (const JournalRecord& r : records) text += journal_line(r);
  return text;
}

}  // namespace

std::string journal_line(const JournalRecord& record) {
  LineWriter w;
  w.field(record.failed ? "F" : "R");
  w.number(static_cast<std::uint64_t>(record.job));
  if (record.files_hashed_with == FileHash::xxh3_64) w.field(kXxh3Tag);
  w.number(record.files.size());
  for (const JournalFile& f : record.files) {
    w.field(f.name);
    w.number(f.size);
    w.field(hex64(f.hash));
  }
  put_numbers(w, record.metrics);
  w.number(record.warnings.size());
  for (const auto& [node, message] : record.warnings) {
    w.field(node);
    w.field(message);
  }
  put_numbers(w, record.counters);
  if (record.failed) {
    w.field(record.node);
    w.field(record.plugin);
    w.field(record.message);
  }
  return w.finish();
}

JournalContents read_journal(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("cannot read " + file.string());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = std::string(kHeader) + "\n";
  if (text.compare(0, header.size(), header) != 0)
    throw Error(file.string() + " is not an estgraph run journal (its first line is not '" + kHeader + "')");
  JournalContents contents;
  std::size_t at = header.size();
  for (int number = 2; at < text.size(); ++number) {
    const std::size_t end = text.find('\n', at);
    const std::string where = "line " + std::to_string(number);
    if (end == std::string::npos) {
      contents.stopped = where + " is torn (no end of line)";
      break;
    }
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    const std::size_t mark = line.rfind("\t#");
    const std::optional<std::uint64_t> checksum =
        mark == std::string::npos ? std::nullopt : parse_hex64(line.substr(mark + 2));
    if (!checksum || *checksum != fnv1a_64(line.data(), mark)) {
      contents.stopped = where + " fails its checksum";
      break;
    }
    std::string why;
    std::optional<JournalRecord> record = parse_record(line.substr(0, mark), why);
    if (!record) {
      contents.stopped = where + " " + why;
      break;
    }
    contents.records.push_back(std::move(*record));
  }
  return contents;
}

RunJournal::RunJournal(const fs::path& file, const std::vector<JournalRecord>& records) : file_(file) {
  write_text_file(file_, journal_text(records));
  fd_ = ::open(file_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw Error("cannot open " + file_.string() + " to append: " + std::strerror(errno));
}

RunJournal::~RunJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void RunJournal::append(const JournalRecord& record) {
  const std::string line = journal_line(record);
  std::lock_guard<std::mutex> lock(mutex_);
  write_all(fd_, line, file_);
}

void RunJournal::append_in_forked_process(const JournalRecord& record) const {
  write_all(fd_, journal_line(record), file_);
}

void sort_journal(const fs::path& file) {
  std::vector<JournalRecord> records = read_journal(file).records;
  std::stable_sort(records.begin(), records.end(),
                   [](const JournalRecord& a, const JournalRecord& b) { return a.job < b.job; });
  write_text_file(file, journal_text(records));
}

std::vector<JournalFile> list_run_files(const fs::path& folder, FileHash hash) {
  std::vector<JournalFile> files;
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(folder, ec))) return files;
  fs::recursive_directory_iterator it(folder, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::file_status status = it->symlink_status(ec);
    if (ec) break;
    if (!fs::is_regular_file(status)) continue;
    const std::uintmax_t size = it->file_size(ec);
    if (ec) break;
    files.push_back(JournalFile{it->path().lexically_relative(folder).generic_string(), size, file_hash(it->path(), hash)});
  }
  if (ec) throw Error("cannot list " + folder.string() + ": " + ec.message());
  std::sort(files.begin(), files.end(), [](const JournalFile& a, const JournalFile& b) { return a.name < b.name; });
  return files;
}

std::string run_files_problem(const fs::path& folder, const std::vector<JournalFile>& expected, FileHash hash) {
  std::vector<JournalFile> found;
  try {
    found = list_run_files(folder, hash);
  } catch (const std::exception& e) {
    return e.what();
  }
  std::map<std::string, const JournalFile*> present;
  for (const JournalFile& f : found) present[f.name] = &f;
  for (const JournalFile& f : expected) {
    const auto it = present.find(f.name);
    if (it == present.end()) return f.name + " is missing";
    if (it->second->size != f.size)
      return f.name + " has " + std::to_string(it->second->size) + " bytes, the journal recorded " + std::to_string(f.size);
    if (it->second->hash != f.hash) return f.name + " changed since it was written (its hash differs from the journal's)";
    present.erase(it);
  }
  if (!present.empty()) return present.begin()->first + " is not in the journal";
  return {};
}

}  // namespace estgraph::framework
