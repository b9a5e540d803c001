#include "estimates_csv_sink.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>
#include <thread>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/shortest_decimal.hpp"

namespace estgraph::plugins {

PluginManifest EstimatesCsvSink::manifest() {
  PluginManifest m;
  m.name = "sink.estimates_csv";
  m.kind = PluginKind::Sink;
  m.version = "1.1.0";  // 1.1: numbers in the shortest round-trip form (was %.17g)
  m.description =
      "Writes <node>_estimates.csv per upstream chain: means, sigmas, truth, NEES, NIS per epoch";
  m.parameters.choice("estimates", "auto", {"auto", "filtered", "smoothed"},
                      "Which estimates to write: auto = smoothed when the chain has a smoother, "
                      "else filtered");
  return m;
}

EstimatesCsvSink::EstimatesCsvSink(const Parameters& params) {
  choice_ = estimation::estimate_choice(params);
}

namespace {

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

/// Rows of the file formatted into one block of memory and written with one fwrite when the
/// next row might not fit, so that a row costs no buffer check per number and no fwrite.
/// Numbers are written by write_csv_decimal: the shortest decimal form that reads back to the
/// same double (the text of std::to_chars: exact like "%.17g", fewer digits, a quarter of its
/// instructions), NaN as "nan".
class RowBlock {
 public:
  /// `longest_row`: the most a row can take, with the room write_csv_decimal needs for its last
  /// number; `rows`: how many rows the file has (a short file gets a small block).
  RowBlock(std::FILE* file, std::size_t longest_row, std::size_t rows)
      : file_(file),
        longest_row_(longest_row),
        size_(std::max(longest_row, std::min(kMostBytes, rows * longest_row))),
        block_(new char[size_]) {}
  char* start() const { return block_.get(); }
  /// Where the next row goes: `end` (the end of the rows so far), or the start of the block
  /// after writing them out when a longest row might not fit after them.
  char* room_for_row(char* end) {
    if (static_cast<std::size_t>(block_.get() + size_ - end) >= longest_row_) return end;
    write(end);
    return block_.get();
  }
  void write(const char* end) {
    std::fwrite(block_.get(), 1, static_cast<std::size_t>(end - block_.get()), file_);
  }

 private:
  static constexpr std::size_t kMostBytes = 256 * 1024;  // few write calls for a long file
  std::FILE* file_;
  std::size_t longest_row_, size_;
  std::unique_ptr<char[]> block_;
};

/// Rows formatted per block of kRowsPerBlock on the threads the host gives the call
/// (RunContext::threads): in each round, `workers` consecutive blocks are formatted at once,
/// block k into buffer k (the calling thread takes the first), then written in order. The file
/// is the same whatever the number of threads.
constexpr std::size_t kRowsPerBlock = 4096;

template <class FormatRow>
void write_rows_on_threads(std::FILE* out, std::size_t rows, std::size_t longest_row, std::size_t workers,
                           const FormatRow& format_row) {
  std::vector<std::unique_ptr<char[]>> buffers(workers);
  for (auto& buffer : buffers) buffer.reset(new char[kRowsPerBlock * longest_row]);
  std::vector<char*> ends(workers);
  const auto format_block = [&](std::size_t k, std::size_t first) {
    char* at = buffers[k].get();
    for (std::size_t t = first, last = std::min(rows, first + kRowsPerBlock); t < last; ++t) at = format_row(at, t);
    ends[k] = at;
  };
  for (std::size_t first = 0; first < rows; first += workers * kRowsPerBlock) {
    std::vector<std::thread> helpers;
    for (std::size_t k = 1; k < workers; ++k) {
      const std::size_t block_first = first + k * kRowsPerBlock;
      if (block_first >= rows) {
        ends[k] = buffers[k].get();
        continue;
      }
      try {
        helpers.emplace_back(format_block, k, block_first);
      } catch (const std::system_error&) {
        format_block(k, block_first);  // no thread to be had: this one formats the block too
      }
    }
    format_block(0, first);
    for (std::thread& helper : helpers) helper.join();
    for (std::size_t k = 0; k < workers; ++k)
      std::fwrite(buffers[k].get(), 1, static_cast<std::size_t>(ends[k] - buffers[k].get()), out);
  }
}

}  // namespace

void EstimatesCsvSink::consume(const std::vector<ChainResult>& inputs, const RunContext& context,
                               Metrics&) {
  for (const ChainResult& chain : inputs) {
    const std::optional<estimation::EstimateSeries> estimates =
        estimation::select_estimates(chain, choice_);
    if (!estimates) {
      context.warning("sink.estimates_csv: upstream node '" + chain.node + "' (a " +
                      plugin_kind_name(chain.kind) + ") has no " +
                      (choice_ == estimation::EstimateChoice::Smoothed ? "smoothed " : "") +
                      "estimates; nothing written for it");
      continue;
    }
    const estimation::ChainStatistics stats = estimation::compute_chain_statistics(chain, *estimates);
    const auto& mean = *estimates->mean;
    const auto& covariance = *estimates->covariance;
    const Eigen::Index n = mean.empty() ? 0 : mean[0].size();
    std::vector<std::string> names;
    if (chain.model != nullptr && chain.model->state_dimension() == n)
      names = chain.model->state_names();
    for (Eigen::Index i = static_cast<Eigen::Index>(names.size()); i < n; ++i)
      names.push_back("x" + std::to_string(i));
    const Eigen::MatrixXd* truth = stats.has_truth ? chain.model->true_states() : nullptr;

    const std::filesystem::path path = context.output_directory / (chain.node + "_estimates.csv");
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "w"));
    if (!file)
      throw DataError(node_label("sink.estimates_csv", context.node) + ": cannot write " +
                      path.string() + ": " + std::strerror(errno));
    std::FILE* out = file.get();
    std::fputs("time[s]", out);
    for (const auto& name : names) std::fprintf(out, ",%s", name.c_str());
    for (const auto& name : names) std::fprintf(out, ",sigma_%s", name.c_str());
    if (stats.has_truth) {
      for (const auto& name : names) std::fprintf(out, ",true_%s", name.c_str());
      std::fputs(",nees", out);
    }
    if (stats.has_innovations) std::fputs(",measurements,nis", out);
    std::fputc('\n', out);
    const std::size_t numbers_per_row = 1 + 2 * static_cast<std::size_t>(n) +
                                        (stats.has_truth ? static_cast<std::size_t>(n) + 1 : 0) +
                                        (stats.has_innovations ? 1 : 0);
    constexpr std::size_t kIntegerBytes = 1 + 11;  // ",-2147483648"
    const std::size_t longest_row = numbers_per_row * (1 + kShortestDecimalBytes) + kIntegerBytes + 1;
    const auto format_row = [&](char* at, std::size_t t) {
      at = write_csv_decimal(at, stats.time[t]);
      const auto x = mean[t];
      const auto P = covariance[t];
      for (Eigen::Index i = 0; i < n; ++i) {
        *at++ = ',';
        at = write_csv_decimal(at, x[i]);
      }
      for (Eigen::Index i = 0; i < n; ++i) {
        *at++ = ',';
        at = write_csv_decimal(at, std::sqrt(P(i, i)));
      }
      if (stats.has_truth) {
        for (Eigen::Index i = 0; i < n; ++i) {
          *at++ = ',';
          at = write_csv_decimal(at, (*truth)(i, static_cast<Eigen::Index>(t)));
        }
        *at++ = ',';
        at = write_csv_decimal(at, stats.nees[t]);
      }
      if (stats.has_innovations) {
        *at++ = ',';
        at = std::to_chars(at, at + kIntegerBytes, stats.measurement_count[t]).ptr;
        *at++ = ',';
        at = write_csv_decimal(at, stats.nis[t]);
      }
      *at++ = '\n';
      return at;
    };
    const std::size_t blocks = (mean.size() + kRowsPerBlock - 1) / kRowsPerBlock;
    const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(context.threads, 1)), blocks);
    if (workers > 1) {
      write_rows_on_threads(out, mean.size(), longest_row, workers, format_row);
    } else {
      RowBlock rows(out, longest_row, mean.size());
      char* end = rows.start();
      for (size_t t = 0; t < mean.size(); ++t) end = format_row(rows.room_for_row(end), t);
      rows.write(end);
    }
    if (std::ferror(out) || std::fflush(out) != 0)
      throw DataError(node_label("sink.estimates_csv", context.node) + ": error while writing " +
                      path.string() + ": " + std::strerror(errno));
  }
}

}  // namespace estgraph::plugins
