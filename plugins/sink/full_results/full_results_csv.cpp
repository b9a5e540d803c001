#include "full_results_csv.hpp"

#include <algorithm>
#include <charconv>
#include <vector>

#include "buffered_text_file.hpp"
#include "estgraph/shortest_decimal.hpp"

namespace estgraph::plugins::full_results {

namespace {

/// RFC 4180 quoting for a header cell that needs it (a state name with a comma or quote).
void header_cell(BufferedTextFile& out, const std::string& cell) {
  out.character(',');
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return out.text(cell);
  out.character('"');
  for (const char c : cell) {
    if (c == '"') out.character('"');
    out.character(c);
  }
  out.character('"');
}

void write_header(BufferedTextFile& out, const ChainQuantities& q) {
  out.text("epoch,time[s]");
  for (const Quantity& v : q.quantities) {
    switch (v.shape) {
      case Shape::Scalar: header_cell(out, v.column); break;
      case Shape::Vector:
        for (int k = 0; k < v.rows; ++k)
          header_cell(out, v.column + "." + (v.labels.empty() ? std::to_string(k) : v.labels[static_cast<std::size_t>(k)]));
        break;
      case Shape::SymmetricMatrix:
        for (int i = 0; i < v.rows; ++i)
          for (int j = i; j < v.cols; ++j) header_cell(out, v.column + "." + std::to_string(i) + "." + std::to_string(j));
        break;
      case Shape::Matrix:
        for (int i = 0; i < v.rows; ++i)
          for (int j = 0; j < v.cols; ++j) header_cell(out, v.column + "." + std::to_string(i) + "." + std::to_string(j));
        break;
    }
  }
  out.character('\n');
}

/// Room for a cell: ',' and a number (write_csv_decimal's room) or an integer (≤ 20 characters).
constexpr std::size_t kCellBytes = 1 + kShortestDecimalBytes;

/// The cells of a row-major table x of `rows` x `cols` values (row i from column i on when
/// `upper_triangle`), each ',' and its value where (i, j) lies in `present`, else empty
/// (padding); one room check per row of cells.
void write_rows(BufferedTextFile& out, const double* x, int rows, int cols, bool upper_triangle,
                Quantity::Extent present, bool integer) {
  for (int i = 0; i < rows; ++i) {
    const int first = upper_triangle ? i : 0;
    const int count = cols - first;
    const int values = i < present.rows ? std::clamp(present.cols - first, 0, count) : 0;
    const double* row = x + static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) + first;
    char* at = out.room(static_cast<std::size_t>(count) * kCellBytes);
    for (int j = 0; j < values; ++j) {
      *at++ = ',';
      at = integer ? std::to_chars(at, at + kCellBytes, static_cast<long long>(row[j])).ptr
                   : write_csv_decimal(at, row[j]);
    }
    for (int j = values; j < count; ++j) *at++ = ',';
    out.commit(at);
  }
}

/// The cells of one quantity at epoch t: its values gathered once (one Map per epoch instead
/// of one per cell), absent ones (padding, before first_epoch) left empty; which ones are
/// present is decided once per epoch.
void write_cells(BufferedTextFile& out, const Quantity& v, int t, std::vector<double>& values) {
  v.gather(t, 0.0, values.data());
  const Quantity::Extent present = v.present_extent(t);
  if (v.shape == Shape::Scalar || v.shape == Shape::Vector)  // one row of v.rows cells
    write_rows(out, values.data(), 1, v.rows, false, {present.cols > 0 ? 1 : 0, present.rows}, v.integer);
  else
    write_rows(out, values.data(), v.rows, v.cols, v.shape == Shape::SymmetricMatrix, present, v.integer);
}

}  // namespace

void write_csv(const ChainQuantities& q, const std::filesystem::path& path) {
  BufferedTextFile out(path);
  write_header(out, q);
  int width = 1;
  for (const Quantity& v : q.quantities) width = std::max(width, v.width());
  std::vector<double> values(static_cast<std::size_t>(width));
  for (int t = 0; t < q.epochs; ++t) {
    out.integer(t);
    out.character(',');
    out.number((*q.time)[static_cast<std::size_t>(t)]);
    for (const Quantity& v : q.quantities) write_cells(out, v, t, values);
    out.character('\n');
  }
  out.close();
}

}  // namespace estgraph::plugins::full_results
