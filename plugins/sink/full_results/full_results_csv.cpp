#include "full_results_csv.hpp"

#include <algorithm>
#include <vector>

#include "buffered_text_file.hpp"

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

/// The cells of one quantity at epoch t: its values gathered once (one Map per epoch instead
/// of one per cell), absent ones (padding, before first_epoch) left empty.
void write_cells(BufferedTextFile& out, const Quantity& v, int t, std::vector<double>& values) {
  v.gather(t, 0.0, values.data());
  const auto cell = [&](int r, int c) {
    out.character(',');
    if (!v.present(t, r, c)) return;
    const double x = values[static_cast<std::size_t>(r * v.cols + c)];
    if (v.integer) out.integer(static_cast<long long>(x));
    else out.number(x);
  };
  switch (v.shape) {
    case Shape::Scalar: cell(0, 0); break;
    case Shape::Vector:
      for (int k = 0; k < v.rows; ++k) cell(k, 0);
      break;
    case Shape::SymmetricMatrix:
      for (int i = 0; i < v.rows; ++i)
        for (int j = i; j < v.cols; ++j) cell(i, j);
      break;
    case Shape::Matrix:
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j < v.cols; ++j) cell(i, j);
      break;
  }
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
