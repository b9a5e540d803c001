#pragma once
/// \file epoch_array.hpp
/// Per-epoch vectors or matrices of a result (FilterResult, SmootherResult), t = 0..T, stored
/// in one contiguous block sized from the data set instead of one heap allocation per epoch.
///
///   array[t]          an Eigen::Map onto entry t (column-major, like Eigen::MatrixXd): read
///                     and assign it like a VectorXd / MatrixXd of fixed size
///                     (array[t] = x; array[t].noalias() = A * B; array[t](i, j)).
///   resize(...)       sets the entry count and sizes; storage is reused when it fits (an EM
///                     loop or a campaign's runs allocate once), values are then unspecified.
///
/// Bind an entry with `auto` (`auto P = result.filtered_covariance[t];`, a Map): a
/// `const Eigen::MatrixXd&` would bind to a temporary copy. Copying an array copies its values.
/// Blocks from 2 MiB on are backed by transparent huge pages where the system offers them
/// (Linux madvise), so that filling a 10^6-epoch result takes few page faults; in `estgraph
/// run` all blocks come from the host's heap, which is advised as a whole.

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

namespace estgraph {

namespace detail {
/// The block of an EpochArray: `count` doubles, uninitialised (large ones huge-page backed).
double* allocate_epoch_block(std::size_t count);
void free_epoch_block(double* block) noexcept;
/// Set by the host when its whole heap is advised for huge pages (framework/run_heap.hpp):
/// blocks then come from malloc unaligned, contiguous with the rest of the heap (2 MiB
/// alignment would leave resident gaps of up to 2 MiB beside every large block).
void set_epoch_blocks_from_advised_heap(bool advised) noexcept;
/// Set by the host while it has an idle core (framework/first_touch_ahead.hpp): called with
/// every newly allocated block of at least 2 MiB, so that another thread first touches it while
/// the caller starts filling it. Null (the default): nothing is called.
using EpochBlockFirstTouch = void (*)(void* block, std::size_t bytes) noexcept;
void set_epoch_block_first_touch(EpochBlockFirstTouch first_touch) noexcept;
}  // namespace detail

template <class Plain>  // Eigen::VectorXd or Eigen::MatrixXd
class EpochArray {
 public:
  using View = Eigen::Map<Plain>;
  using ConstView = Eigen::Map<const Plain>;

  EpochArray() = default;
  /// The given entries in order (e.g. `result.filtered_mean = {x0, x1};`).
  EpochArray(std::initializer_list<Plain> entries) {
    for (const Plain& entry : entries) push_back(entry);
  }
  EpochArray(const EpochArray& other) { *this = other; }
  EpochArray(EpochArray&& other) noexcept { swap(other); }
  EpochArray& operator=(const EpochArray& other) {
    if (this == &other) return *this;
    count_ = other.count_;
    uniform_rows_ = other.uniform_rows_;
    uniform_cols_ = other.uniform_cols_;
    offsets_ = other.offsets_;
    shapes_ = other.shapes_;
    reserve_values(other.values_);
    std::copy(other.block_, other.block_ + other.values_, block_);
    return *this;
  }
  EpochArray& operator=(EpochArray&& other) noexcept {
    swap(other);
    return *this;
  }
  ~EpochArray() { detail::free_epoch_block(block_); }

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

  View operator[](std::size_t t) { return View(block_ + offset(t), rows(t), cols(t)); }
  ConstView operator[](std::size_t t) const { return ConstView(block_ + offset(t), rows(t), cols(t)); }
  View front() { return (*this)[0]; }
  ConstView front() const { return (*this)[0]; }
  View back() { return (*this)[count_ - 1]; }
  ConstView back() const { return (*this)[count_ - 1]; }

  /// `count` entries of rows x cols each (cols = 1 for vectors).
  void resize(std::size_t count, Eigen::Index rows, Eigen::Index cols = 1) {
    count_ = count;
    uniform_rows_ = rows;
    uniform_cols_ = cols;
    offsets_.clear();
    shapes_.clear();
    reserve_values(count * static_cast<std::size_t>(rows * cols));
  }
  /// `count` entries, entry t of rows_of(t) x cols_of(t) (e.g. m_t x m_t innovation
  /// covariances).
  template <class Rows, class Cols>
  void resize_each(std::size_t count, Rows rows_of, Cols cols_of) {
    count_ = count;
    uniform_rows_ = uniform_cols_ = -1;
    offsets_.resize(count + 1);
    shapes_.resize(count);
    std::size_t total = 0;
    for (std::size_t t = 0; t < count; ++t) {
      const Eigen::Index r = rows_of(t), c = cols_of(t);
      shapes_[t] = {static_cast<std::int32_t>(r), static_cast<std::int32_t>(c)};
      offsets_[t] = total;
      total += static_cast<std::size_t>(r * c);
    }
    offsets_[count] = total;
    reserve_values(total);
  }
  /// Appends an entry (a copy of `value`, any shape), growing the block geometrically: for
  /// results assembled entry by entry (tests, hand-made results). Filters size with resize().
  template <class Derived>
  void push_back(const Eigen::DenseBase<Derived>& value) {
    const Eigen::Index r = value.rows(), c = value.cols();
    if (count_ == 0 && uniform_rows_ >= 0) {
      uniform_rows_ = r;
      uniform_cols_ = c;
    } else if (uniform_rows_ >= 0 && (r != uniform_rows_ || c != uniform_cols_)) {
      use_shapes();
    }
    const std::size_t size = static_cast<std::size_t>(r * c);
    if (values_ + size > capacity_) {
      const std::size_t capacity = std::max(values_ + size, 2 * capacity_);
      double* block = detail::allocate_epoch_block(capacity);
      std::copy(block_, block_ + values_, block);
      detail::free_epoch_block(block_);
      block_ = block;
      capacity_ = capacity;
    }
    if (uniform_rows_ < 0) {
      if (offsets_.empty()) offsets_.push_back(0);
      shapes_.push_back({static_cast<std::int32_t>(r), static_cast<std::int32_t>(c)});
      offsets_.push_back(values_ + size);
    }
    Eigen::Map<Plain>(block_ + values_, r, c) = value;
    values_ += size;
    ++count_;
  }
  /// Every entry set to zero.
  void set_zero() { std::fill(block_, block_ + values_, 0.0); }
  /// No entries (the storage is kept for the next resize).
  void clear() { resize(0, 0, 0); }

  /// All values, entry after entry (each column-major).
  const double* data() const { return block_; }
  std::size_t value_count() const { return values_; }

  void swap(EpochArray& other) noexcept {
    std::swap(block_, other.block_);
    std::swap(capacity_, other.capacity_);
    std::swap(values_, other.values_);
    std::swap(count_, other.count_);
    std::swap(uniform_rows_, other.uniform_rows_);
    std::swap(uniform_cols_, other.uniform_cols_);
    offsets_.swap(other.offsets_);
    shapes_.swap(other.shapes_);
  }

  /// Same entries: count, shapes and values (NaN ≠ NaN).
  friend bool operator==(const EpochArray& a, const EpochArray& b) {
    if (a.count_ != b.count_) return false;
    for (std::size_t t = 0; t < a.count_; ++t)
      if (a.rows(t) != b.rows(t) || a.cols(t) != b.cols(t) || !(a[t].array() == b[t].array()).all()) return false;
    return true;
  }
  friend bool operator!=(const EpochArray& a, const EpochArray& b) { return !(a == b); }

  /// Range-for over the entries (Map values).
  template <class Array, class Value>
  class Iterator {
   public:
    Iterator(Array* array, std::size_t t) : array_(array), t_(t) {}
    Value operator*() const { return (*array_)[t_]; }
    Iterator& operator++() {
      ++t_;
      return *this;
    }
    bool operator!=(const Iterator& other) const { return t_ != other.t_; }

   private:
    Array* array_;
    std::size_t t_;
  };
  Iterator<EpochArray, View> begin() { return {this, 0}; }
  Iterator<EpochArray, View> end() { return {this, count_}; }
  Iterator<const EpochArray, ConstView> begin() const { return {this, 0}; }
  Iterator<const EpochArray, ConstView> end() const { return {this, count_}; }

 private:
  struct Shape {
    std::int32_t rows, cols;
  };
  std::size_t offset(std::size_t t) const {
    return uniform_rows_ >= 0 ? t * static_cast<std::size_t>(uniform_rows_ * uniform_cols_) : offsets_[t];
  }
  Eigen::Index rows(std::size_t t) const { return uniform_rows_ >= 0 ? uniform_rows_ : shapes_[t].rows; }
  Eigen::Index cols(std::size_t t) const { return uniform_rows_ >= 0 ? uniform_cols_ : shapes_[t].cols; }
  /// From one shape for all entries to a shape per entry.
  void use_shapes() {
    const std::size_t size = static_cast<std::size_t>(uniform_rows_ * uniform_cols_);
    offsets_.resize(count_ + 1);
    shapes_.assign(count_, {static_cast<std::int32_t>(uniform_rows_), static_cast<std::int32_t>(uniform_cols_)});
    for (std::size_t t = 0; t <= count_; ++t) offsets_[t] = t * size;
    uniform_rows_ = uniform_cols_ = -1;
  }
  void reserve_values(std::size_t values) {
    values_ = values;
    if (values <= capacity_) return;
    detail::free_epoch_block(block_);
    block_ = nullptr;
    capacity_ = 0;
    block_ = detail::allocate_epoch_block(values);
    capacity_ = values;
  }

  double* block_ = nullptr;
  std::size_t capacity_ = 0;  // doubles
  std::size_t values_ = 0;    // doubles in use
  std::size_t count_ = 0;
  Eigen::Index uniform_rows_ = 0, uniform_cols_ = 0;  // -1: per-entry shapes_
  std::vector<std::size_t> offsets_;                  // per entry (+ end), when not uniform
  std::vector<Shape> shapes_;
};

/// Per-epoch vectors (x_{t|t}, innovations, ...) and matrices (P_{t|t}, S_t, ...).
using EpochVectors = EpochArray<Eigen::VectorXd>;
using EpochMatrices = EpochArray<Eigen::MatrixXd>;

}  // namespace estgraph
