#include "full_results_hdf5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/version.hpp"

namespace estgraph::plugins::full_results {

bool hdf5_available() { return true; }

namespace {

/// The one lock around every HDF5 call of the process (the serial library is not reentrant).
std::mutex& hdf5_mutex() {
  static std::mutex mutex;
  return mutex;
}

/// HDF5's own description of the error it just reported (innermost frame), for messages; the
/// library's printing of its error stack is switched off (plugins never print).
herr_t collect_error(unsigned n, const H5E_error2_t* e, void* out) {
  auto& text = *static_cast<std::string*>(out);
  if (n == 0 && e->desc != nullptr) text = e->desc;
  return 0;
}

std::string hdf5_error() {
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &text);
  H5Eclear2(H5E_DEFAULT);
  return text.empty() ? "HDF5 error" : text;
}

/// An HDF5 identifier closed by its own close function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what, const std::filesystem::path& file)
      : id_(id), close_(close) {
    if (id_ < 0) throw DataError(file.string() + ": " + what + ": " + hdf5_error());
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  /// Closes now, reporting a failure (a file's final flush happens here).
  void close(const std::string& what, const std::filesystem::path& file) {
    const hid_t id = id_;
    id_ = -1;
    if (close_(id) < 0) throw DataError(file.string() + ": " + what + ": " + hdf5_error());
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

class Writer {
 public:
  Writer(const Hdf5Target& target) : target_(target) {}
  void run(const std::vector<ChainQuantities>& chains);

 private:
  void check(herr_t status, const std::string& what) const {
    if (status < 0) throw DataError(target_.file.string() + ": " + what + ": " + hdf5_error());
  }
  hid_t open_or_create_file();
  void string_attribute(hid_t object, const char* name, const std::string& value);
  void string_list_attribute(hid_t object, const char* name, const std::vector<std::string>& values);
  void real_attribute(hid_t object, const char* name, const double* values, hsize_t count, bool scalar);
  void integer_attribute(hid_t object, const char* name, int value);
  void chain(hid_t run_group, const ChainQuantities& q);
  void quantity(hid_t group, const std::string& where, const ChainQuantities& q, const Quantity& v);
  /// The values of `v` through the reused buffers, in blocks of `block` epochs.
  void write_gathered(hid_t dataset, hid_t file_space, const Quantity& v, const hsize_t* dims, int rank,
                      hsize_t block, const std::string& what);
  void time(hid_t group, const std::string& where, const ChainQuantities& q);

  const Hdf5Target& target_;
  std::vector<double> reals_;      // block buffers, reused by every dataset of the run
  std::vector<std::int32_t> ints_;
};

hid_t Writer::open_or_create_file() {
  std::error_code ec;
  if (std::filesystem::exists(target_.file, ec))
    return H5Fopen(target_.file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  // Create it with stdio first: a folder that cannot be written to gets the system's reason
  // in one line rather than HDF5's error stack. "x": never another writer's file.
  std::FILE* probe = std::fopen(target_.file.c_str(), "wbx");
  if (probe == nullptr) throw DataError("cannot write " + target_.file.string() + ": " + std::strerror(errno));
  std::fclose(probe);
  const hid_t file = H5Fcreate(target_.file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) return file;
  string_attribute(file, "format", "estgraph full results 1 (docs/full_results.md)");
  string_attribute(file, "estgraph_version", ESTGRAPH_VERSION_STRING);
  std::ifstream resolved(target_.resolved_yaml, std::ios::binary);
  if (resolved) {
    std::ostringstream text;
    text << resolved.rdbuf();
    string_attribute(file, "resolved_yaml", text.str());
  }
  return file;
}

void Writer::string_attribute(hid_t object, const char* name, const std::string& value) {
  string_list_attribute(object, name, {value});
}

void Writer::string_list_attribute(hid_t object, const char* name, const std::vector<std::string>& values) {
  const std::string what = std::string("writing attribute ") + name;
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, what, target_.file);
  check(H5Tset_size(type.get(), H5T_VARIABLE), what);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), what);
  const hsize_t count = values.size();
  // One string: a scalar attribute (h5py reads a str, MATLAB a char array); several: a list.
  Handle space(values.size() == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr), H5Sclose, what,
               target_.file);
  Handle attribute(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, what,
                   target_.file);
  std::vector<const char*> pointers;
  for (const std::string& v : values) pointers.push_back(v.c_str());
  if (!pointers.empty()) check(H5Awrite(attribute.get(), type.get(), pointers.data()), what);
}

void Writer::real_attribute(hid_t object, const char* name, const double* values, hsize_t count, bool scalar) {
  const std::string what = std::string("writing attribute ") + name;
  Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr), H5Sclose, what, target_.file);
  Handle attribute(H5Acreate2(object, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, what,
                   target_.file);
  if (scalar || count > 0) check(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, values), what);
}

void Writer::integer_attribute(hid_t object, const char* name, int value) {
  const std::string what = std::string("writing attribute ") + name;
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, what, target_.file);
  Handle attribute(H5Acreate2(object, name, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, what,
                   target_.file);
  const std::int32_t v = value;
  check(H5Awrite(attribute.get(), H5T_NATIVE_INT32, &v), what);
}

/// Epochs per block written at once: about 1 MiB of values, so memory stays bounded whatever T.
hsize_t block_epochs(int width) { return std::max<hsize_t>(1, (hsize_t{1} << 17) / static_cast<hsize_t>(std::max(width, 1))); }

void Writer::time(hid_t group, const std::string& where, const ChainQuantities& q) {
  const std::string what = "writing " + where + "/time";
  const hsize_t epochs = static_cast<hsize_t>(q.epochs);
  Handle space(H5Screate_simple(1, &epochs, nullptr), H5Sclose, what, target_.file);
  Handle dataset(H5Dcreate2(group, "time", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose, what, target_.file);
  if (epochs > 0) check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, q.time->data()), what);
  string_attribute(dataset.get(), "description", "t, time of epoch t = 0..T (" + q.time_scale + ")");
  string_attribute(dataset.get(), "units", "s");
}

void Writer::quantity(hid_t group, const std::string& where, const ChainQuantities& q, const Quantity& v) {
  const std::string what = "writing " + where + "/" + v.dataset;
  const int width = v.width();
  const bool matrix = v.shape == Shape::Matrix || v.shape == Shape::SymmetricMatrix;
  hsize_t dims[3] = {static_cast<hsize_t>(q.epochs), static_cast<hsize_t>(v.rows), static_cast<hsize_t>(v.cols)};
  const int rank = v.shape == Shape::Scalar ? 1 : (matrix ? 3 : 2);
  const hsize_t block = std::min<hsize_t>(std::max<hsize_t>(dims[0], 1), block_epochs(width));

  Handle file_space(H5Screate_simple(rank, dims, nullptr), H5Sclose, what, target_.file);
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what, target_.file);
  if (target_.compression > 0 && dims[0] > 0) {
    hsize_t chunk[3] = {block, dims[1], dims[2]};
    check(H5Pset_chunk(properties.get(), rank, chunk), what);
    check(H5Pset_shuffle(properties.get()), what);
    check(H5Pset_deflate(properties.get(), static_cast<unsigned>(target_.compression)), what);
  }
  const hid_t file_type = v.integer ? H5T_STD_I32LE : H5T_IEEE_F64LE;
  Handle dataset(H5Dcreate2(group, v.dataset.c_str(), file_type, file_space.get(), H5P_DEFAULT, properties.get(),
                            H5P_DEFAULT),
                 H5Dclose, what, target_.file);

  if (const double* table = v.contiguous_values(q.epochs); table != nullptr && dims[0] > 0) {
    check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, table), what);
  } else {
    write_gathered(dataset.get(), file_space.get(), v, dims, rank, block, what);
  }
  string_attribute(dataset.get(), "description", v.description);
  if (!v.units.empty()) string_list_attribute(dataset.get(), "units", v.units);
}

void Writer::write_gathered(hid_t dataset, hid_t file_space, const Quantity& v, const hsize_t* dims, int rank,
                            hsize_t block, const std::string& what) {
  // Streamed: epochs [first, first + count) are gathered into one buffer and written as a
  // hyperslab; padding is NaN (reals) or -1 (integers).
  const int width = v.width();
  const double absent = v.integer ? -1.0 : std::numeric_limits<double>::quiet_NaN();
  reals_.resize(static_cast<std::size_t>(block) * static_cast<std::size_t>(width));
  if (v.integer) ints_.resize(reals_.size());
  for (hsize_t first = 0; first < dims[0]; first += block) {
    const hsize_t count = std::min(block, dims[0] - first);
    for (hsize_t e = first; e < first + count; ++e)
      v.gather(static_cast<int>(e), absent, reals_.data() + (e - first) * static_cast<hsize_t>(width));
    if (v.integer)
      std::transform(reals_.begin(), reals_.begin() + static_cast<std::ptrdiff_t>(count) * width, ints_.begin(),
                     [](double x) { return static_cast<std::int32_t>(x); });
    hsize_t start[3] = {first, 0, 0};
    hsize_t extent[3] = {count, dims[1], dims[2]};
    check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, extent, nullptr), what);
    Handle memory_space(H5Screate_simple(rank, extent, nullptr), H5Sclose, what, target_.file);
    if (v.integer)
      check(H5Dwrite(dataset, H5T_NATIVE_INT32, memory_space.get(), file_space, H5P_DEFAULT, ints_.data()), what);
    else
      check(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space, H5P_DEFAULT, reals_.data()), what);
  }
}

void Writer::chain(hid_t run_group, const ChainQuantities& q) {
  const std::string where = target_.run_group + "/" + q.chain;
  const std::string what = "creating group " + where;
  Handle group(H5Gcreate2(run_group, q.chain.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, what,
               target_.file);
  string_list_attribute(group.get(), "state_names", q.state_names);
  string_list_attribute(group.get(), "state_units", q.state_units);
  real_attribute(group.get(), "log_likelihood", &q.log_likelihood, 1, true);
  string_list_attribute(group.get(), "parameter_names", q.parameter_names);
  real_attribute(group.get(), "parameters", q.parameters.data(), static_cast<hsize_t>(q.parameters.size()), false);
  string_attribute(group.get(), "filter_node", q.filter_node);
  string_attribute(group.get(), "smoother_node", q.smoother_node);
  string_attribute(group.get(), "learner_node", q.learner_node);
  string_attribute(group.get(), "data_set", q.data_set);
  string_attribute(group.get(), "time_scale", q.time_scale);
  time(group.get(), where, q);
  for (const Quantity& v : q.quantities) quantity(group.get(), where, q, v);
}

void Writer::run(const std::vector<ChainQuantities>& chains) {
  Handle file(open_or_create_file(), H5Fclose, "opening the campaign file", target_.file);
  const std::string what = "creating group " + target_.run_group;
  if (H5Lexists(file.get(), target_.run_group.c_str(), H5P_DEFAULT) > 0)
    throw DataError(target_.file.string() + ": already holds " + target_.run_group +
                    "; every run writes its group once (is the file another campaign's?)");
  H5Eclear2(H5E_DEFAULT);  // H5Lexists fails on a missing intermediate group: not an error here
  Handle links(H5Pcreate(H5P_LINK_CREATE), H5Pclose, what, target_.file);
  check(H5Pset_create_intermediate_group(links.get(), 1), what);
  Handle run_group(H5Gcreate2(file.get(), target_.run_group.c_str(), links.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                   what, target_.file);
  integer_attribute(run_group.get(), "run_index", target_.run_index);
  for (const ChainQuantities& q : chains) chain(run_group.get(), q);
  run_group.close("closing " + target_.run_group, target_.file);
  file.close("closing the file", target_.file);
}

}  // namespace

void write_hdf5(const std::vector<ChainQuantities>& chains, const Hdf5Target& target) {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Writer(target).run(chains);
}

}  // namespace estgraph::plugins::full_results
