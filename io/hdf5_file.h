// A small RAII layer over the HDF5 1.10 C library (serial build), used for the rsym output
// file (format described in docs/FORMAT.md).
//
// Implemented by io/hdf5_common.cpp (shared helpers), io/hdf5_writer.cpp (Hdf5Writer,
// AppendableDataset) and io/hdf5_reader.cpp (Hdf5Reader). This header does not include
// <hdf5.h>: HDF5 identifiers are held as opaque std::int64_t (hid_t is int64_t in HDF5 1.10),
// and only io/hdf5_internal.h and those three .cpp files see the HDF5 API.
//
// Errors:
//   * Hdf5Writer (create, write, close) throws rsym::OutputException;
//   * Hdf5Reader, and opening an existing file for editing, throw rsym::InvalidInputException
//     when the file is missing, is not HDF5, or lacks the requested dataset or attribute.
// Every message is one line naming the file and the object, e.g.
//   "out.h5: dataset /geodesics/distance not found".
// HDF5's own error-stack printing is switched off in every thread that calls into this layer
// (a per-thread setting of the thread-safe library); the reason HDF5 reports is appended in
// parentheses when useful.
//
// Threading: NOT thread-safe. Debian's serial libhdf5 is built thread-safe (libhdf5.settings:
// "Threadsafety: yes": one global lock, error stacks per thread), but these classes keep state
// of their own without a lock, and the global lock would serialise concurrent I/O anyway. In
// the flow graph, a single serial node (concurrency 1) owns the Hdf5Writer and every
// AppendableDataset made from it; no other node may call into this layer while it runs.
//
// Paths: objects are named by absolute HDF5 paths ("/mesh/vertices"); a missing leading '/'
// is added. "/" is the root group. Groups are created as needed. set_base_group(G) makes every
// later path relative to the group G instead ("/" is G itself, "/slippage" is G/slippage), so
// one layout can be read or written at the root or inside a group (a results file's scales).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace rsym {

class Hdf5Writer;

namespace hdf5_detail {

// Element types supported by datasets. Stored little-endian in the file.
enum class ElementType { Float64, Float32, Int32, Int64, UInt8 };

template <class T>
struct ElementTypeOf;  // undefined for unsupported types: compile error
template <>
struct ElementTypeOf<double> { static constexpr ElementType value = ElementType::Float64; };
template <>
struct ElementTypeOf<float> { static constexpr ElementType value = ElementType::Float32; };
template <>
struct ElementTypeOf<std::int32_t> { static constexpr ElementType value = ElementType::Int32; };
template <>
struct ElementTypeOf<std::int64_t> { static constexpr ElementType value = ElementType::Int64; };
template <>
struct ElementTypeOf<std::uint8_t> { static constexpr ElementType value = ElementType::UInt8; };

struct FileState;    // shared by a writer and its appendable datasets (io/hdf5_writer.cpp)
struct AppendState;  // one growable dataset (io/hdf5_writer.cpp)

// Untyped core of AppendableDataset<T>.
class AppendableBase {
 public:
  AppendableBase() = default;
  AppendableBase(AppendableBase&&) noexcept = default;
  AppendableBase& operator=(AppendableBase&& other) noexcept;
  AppendableBase(const AppendableBase&) = delete;
  AppendableBase& operator=(const AppendableBase&) = delete;
  ~AppendableBase();

  std::size_t rows() const;  // rows appended so far, including rows still buffered
  std::size_t cols() const;
  const std::string& path() const;
  bool is_open() const;
  void flush();  // writes buffered rows to the file
  void close();  // flushes and closes the dataset; later append() throws

 protected:
  void append_raw(const void* data, std::size_t rows);
  // Appends n_values / cols() rows; throws if n_values is not a multiple of cols().
  void append_values_raw(const void* data, std::size_t n_values);

 private:
  friend class ::rsym::Hdf5Writer;
  explicit AppendableBase(std::shared_ptr<AppendState> state);
  std::shared_ptr<AppendState> state_;
};

}  // namespace hdf5_detail

// A growable dataset for streaming: created with 0 rows and unlimited maximum rows; append()
// extends it. Rows are buffered and written one whole chunk at a time (better compression,
// no read-modify-write of partial chunks); the remainder is written by flush(), close(),
// the destructor, or Hdf5Writer::close() — whichever comes first.
//
// Destroying an AppendableDataset flushes it; if that flush fails, the error is kept and
// thrown by Hdf5Writer::close(), so no data is lost silently as long as close() is called.
// Once the writer is closed or destroyed, append() throws OutputException.
template <class T>
class AppendableDataset : public hdf5_detail::AppendableBase {
 public:
  AppendableDataset() = default;  // not open; assign from Hdf5Writer::create_appendable

  // Appends `rows` rows of cols() values each, row-major. rows == 0 is a no-op.
  void append(const T* data, std::size_t rows) { append_raw(data, rows); }
  // Appends data.size() / cols() rows; data.size() must be a multiple of cols().
  void append(const std::vector<T>& data) { append_values_raw(data.data(), data.size()); }

 private:
  friend class Hdf5Writer;
  explicit AppendableDataset(hdf5_detail::AppendableBase&& base)
      : hdf5_detail::AppendableBase(std::move(base)) {}
};

// Writes an HDF5 file.
//
// Mode::Create (default): the file is written as a temporary unique to the run
// (PATH.tmp.<pid>.<random>, io/output_file.h), created exclusively, and renamed to
// PATH by a successful close(). If the writer is destroyed without close() (an exception
// unwinding, a failed write), the temporary is removed and PATH is left untouched, so an incomplete
// file never appears under the final name.
//
// Mode::Edit: opens an existing PATH read-write, in place (not atomic: if the process dies in
// the middle, the file may be damaged; `rsym reclassify` therefore edits a temporary copy). A missing or non-HDF5
// PATH throws InvalidInputException. HDF5 does not reclaim the space of a replaced dataset;
// `h5repack` does.
//
// In both modes write_dataset() and write_attribute() replace an existing dataset or attribute
// of the same name.
class Hdf5Writer {
 public:
  enum class Mode { Create, Edit };

  explicit Hdf5Writer(const std::string& path, Mode mode = Mode::Create);
  ~Hdf5Writer();  // closes quietly (see above); never throws
  Hdf5Writer(Hdf5Writer&&) noexcept;
  Hdf5Writer& operator=(Hdf5Writer&&) noexcept;
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  // Flushes every open AppendableDataset, closes the file and (Mode::Create) renames the temporary
  // to PATH. Throws OutputException on any error, including a deferred flush error. Idempotent.
  void close();
  bool is_open() const;
  const std::string& path() const { return path_; }  // the final path, as given

  // Attributes on a group or dataset (`object` "/" is the root group; a missing object is
  // created as a group). Strings are fixed-length UTF-8, NUL-terminated; doubles are IEEE
  // float64 and integers int64, both scalar.
  void write_attribute(const std::string& object, const std::string& name, const std::string& value);
  void write_attribute(const std::string& object, const std::string& name, const char* value) {
    write_attribute(object, name, std::string(value));
  }
  void write_attribute(const std::string& object, const std::string& name, double value);
  void write_attribute(const std::string& object, const std::string& name, std::int64_t value);
  // Any other integer type (int, std::size_t, ...) is stored as int64.
  template <class I, std::enable_if_t<std::is_integral<I>::value && !std::is_same<I, bool>::value &&
                                          !std::is_same<I, std::int64_t>::value, int> = 0>
  void write_attribute(const std::string& object, const std::string& name, I value) {
    write_attribute(object, name, static_cast<std::int64_t>(value));
  }

  // A whole dataset of rows x cols values, row-major; cols == 1 makes a 1-D dataset of
  // `rows` values. T is one of double, float, int32_t, int64_t, uint8_t. Chunked (chunk rows =
  // min(rows, 65536), at least 1, fewer if a chunk would exceed 4 MiB), shuffle + deflate
  // level 1. rows == 0 is allowed (an empty dataset; its maximum rows are unlimited).
  template <class T>
  void write_dataset(const std::string& path, const T* data, std::size_t rows, std::size_t cols = 1) {
    write_dataset_raw(path, hdf5_detail::ElementTypeOf<T>::value, data, rows, cols);
  }
  // data.size() / cols rows; data.size() must be a multiple of cols.
  template <class T>
  void write_dataset(const std::string& path, const std::vector<T>& data, std::size_t cols = 1);

  // Whether a dataset's chunks go through shuffle + deflate (level 1), or are stored as they are
  // (for data that deflate hardly shrinks, such as unit vectors in float).
  enum class Compression { Deflate, None };
  // A growable dataset of 0 x cols values (1-D if cols == 1), maximum rows unlimited, chunks of
  // chunk_rows rows (at least 1).
  template <class T>
  AppendableDataset<T> create_appendable(const std::string& path, std::size_t cols = 1,
                                         std::size_t chunk_rows = 65536,
                                         Compression compression = Compression::Deflate);

  bool has(const std::string& path) const;  // a group or dataset exists at path
  void remove(const std::string& path);     // unlinks a group or dataset; no-op if absent

  // An external link at link_path (parent groups created) to target_object in target_file;
  // replaces an existing link. A relative target_file is resolved by HDF5 when the link is
  // followed (see io/index_file.h for the rule rsym relies on). The target need not exist yet.
  void write_external_link(const std::string& link_path, const std::string& target_file,
                           const std::string& target_object = "/");
  // A soft link at link_path to target_path, an absolute path in this file (not under the
  // base group); replaces an existing link.
  void write_soft_link(const std::string& link_path, const std::string& target_path);

  // Later paths are inside `group` ("" or "/": the root again); see Paths above.
  void set_base_group(const std::string& group);

 private:
  void write_dataset_raw(const std::string& path, hdf5_detail::ElementType type, const void* data,
                         std::size_t rows, std::size_t cols);
  hdf5_detail::AppendableBase create_appendable_raw(const std::string& path,
                                                    hdf5_detail::ElementType type,
                                                    std::size_t cols, std::size_t chunk_rows,
                                                    Compression compression);
  void close_quietly() noexcept;
  void check_values(const std::string& path, std::size_t n_values, std::size_t cols) const;

  std::string resolve(const std::string& path) const;
  // The resolved link_path, checked (open, not the root) and free (an existing link removed).
  std::string prepare_link(const std::string& link_path);

  std::string path_;  // final path (used in messages)
  std::string tmp_path_;  // the file actually written (== path_ in Mode::Edit)
  Mode mode_ = Mode::Create;
  std::shared_ptr<hdf5_detail::FileState> state_;
  std::string base_;  // set_base_group's group, "" for the root
};

// Reads an HDF5 file (opened read-only). Every failure throws InvalidInputException.
class Hdf5Reader {
 public:
  explicit Hdf5Reader(const std::string& path);
  ~Hdf5Reader();
  Hdf5Reader(Hdf5Reader&&) noexcept;
  Hdf5Reader& operator=(Hdf5Reader&&) noexcept;
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  const std::string& path() const { return path_; }

  bool has(const std::string& path) const;  // a group or dataset exists at path
  bool has_attribute(const std::string& object, const std::string& name) const;
  // Dimensions of a dataset ({rows} for 1-D, {rows, cols} for 2-D, {} for a scalar).
  std::vector<std::size_t> shape(const std::string& path) const;

  // The whole dataset, row-major, converted by HDF5 from the stored numeric type to T.
  template <class T>
  std::vector<T> read(const std::string& path) const {
    std::vector<T> out(element_count(path));
    read_raw(path, hdf5_detail::ElementTypeOf<T>::value, out.data(), out.size());
    return out;
  }

  // Fixed- or variable-length string attributes (trailing NULs removed).
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  // Any numeric scalar attribute, converted to double.
  double read_double_attribute(const std::string& object, const std::string& name) const;
  // An integer scalar attribute (a floating-point one is rejected).
  std::int64_t read_int_attribute(const std::string& object, const std::string& name) const;

  // Later paths are inside `group` ("" or "/": the root again); see Paths above.
  void set_base_group(const std::string& group);

 private:
  std::string resolve(const std::string& path) const;
  std::size_t element_count(const std::string& path) const;
  void read_raw(const std::string& path, hdf5_detail::ElementType type, void* out,
                std::size_t count) const;

  std::string path_;
  std::int64_t file_ = -1;  // hid_t
  std::string base_;  // set_base_group's group, "" for the root
};

// ---- template definitions ------------------------------------------------------------------

template <class T>
void Hdf5Writer::write_dataset(const std::string& path, const std::vector<T>& data, std::size_t cols) {
  check_values(path, data.size(), cols);
  write_dataset(path, data.data(), cols == 0 ? 0 : data.size() / cols, cols);
}

template <class T>
AppendableDataset<T> Hdf5Writer::create_appendable(const std::string& path, std::size_t cols,
                                                   std::size_t chunk_rows, Compression compression) {
  return AppendableDataset<T>(
      create_appendable_raw(path, hdf5_detail::ElementTypeOf<T>::value, cols, chunk_rows, compression));
}

}  // namespace rsym
