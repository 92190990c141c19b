// Writing side of io/hdf5_file.h: Hdf5Writer, and the growable datasets (AppendableBase over
// AppendState) that share the writer's FileState.
#include "io/hdf5_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <zlib.h>

#include "io/hdf5_internal.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "kernels/errors.h"

namespace rsym {

using namespace hdf5_internal;

// ---- FileState, AppendState, AppendableBase -------------------------------------------------

namespace hdf5_detail {

// One chunk through the dataset's filter pipeline (shuffle, then deflate at kDeflateLevel; see
// dataset_create_plist), as H5Dwrite_chunk takes it. `filter_mask` marks deflate as skipped
// when it does not shrink the chunk, as HDF5 does for an optional filter.
struct FilteredChunk {
  std::vector<unsigned char> bytes;
  std::uint32_t filter_mask = 0;
};

FilteredChunk filter_chunk(const unsigned char* data, std::size_t nbytes, std::size_t element_bytes) {
  std::vector<unsigned char> shuffled(nbytes);
  const std::size_t n = nbytes / element_bytes;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < element_bytes; ++j) shuffled[j * n + i] = data[i * element_bytes + j];
  std::copy(data + n * element_bytes, data + nbytes, shuffled.begin() + static_cast<std::ptrdiff_t>(n * element_bytes));
  FilteredChunk chunk;
  uLongf size = compressBound(static_cast<uLong>(nbytes));
  chunk.bytes.resize(size);
  if (compress2(chunk.bytes.data(), &size, shuffled.data(), static_cast<uLong>(nbytes), static_cast<int>(kDeflateLevel)) == Z_OK &&
      size < nbytes) {
    chunk.bytes.resize(size);
  } else {
    chunk.bytes = std::move(shuffled);
    chunk.filter_mask = 1u << 1;  // the second filter, deflate, not applied
  }
  return chunk;
}

struct FileState {
  hid_t file = -1;
  std::string display;  // the final file name, for messages
  std::vector<std::weak_ptr<AppendState>> appendables;
  std::string deferred_error;  // a flush error from an AppendableDataset destructor
};

struct AppendState {
  std::shared_ptr<FileState> file;
  hid_t dset = -1;
  ElementType type = ElementType::Float64;
  std::string path;
  std::size_t cols = 1;
  std::size_t chunk_rows = 1;
  std::size_t written_rows = 0;
  std::size_t buffered_rows = 0;
  std::vector<unsigned char> buffer;
  bool filtered = true;  // shuffle + deflate (dataset_create_plist), or chunks stored as they are

  std::size_t row_bytes() const { return cols * element_size(type); }
  std::string where() const { return (file ? file->display : std::string()) + ": dataset " + path; }

  void check_open() const {
    if (!file) throw OutputException("appendable dataset is not open");
    if (file->file < 0) throw OutputException(where() + ": written after the file was closed");
    if (dset < 0) throw OutputException(where() + ": written after the dataset was closed");
  }

  // Extends the dataset by `rows` and writes them. Whole chunks (rows starting on a chunk
  // boundary) of a filtered dataset are filtered in parallel, then written one after another with
  // H5Dwrite_chunk; only the HDF5 calls are serial. The rest (a partial last chunk, an unfiltered
  // dataset) goes through H5Dwrite.
  void write_rows(const void* data, std::size_t rows) {
    if (rows == 0) return;
    init_hdf5();
    const int rank = cols == 1 ? 1 : 2;
    const hsize_t new_dims[2] = {static_cast<hsize_t>(written_rows + rows), static_cast<hsize_t>(cols)};
    if (H5Dset_extent(dset, new_dims) < 0) throw OutputException(where() + ": cannot extend" + hdf5_reason());
    const std::size_t whole_chunks = filtered && written_rows % chunk_rows == 0 ? rows / chunk_rows : 0;
    if (whole_chunks > 0) {
      const auto* bytes = static_cast<const unsigned char*>(data);
      const std::size_t chunk_bytes = chunk_rows * row_bytes();
      std::vector<FilteredChunk> filtered(whole_chunks);
      // Isolated: while it waits for its chunks, the writer's thread takes only those, never a
      // long job of another stage, so the serial writer is back as soon as its chunks are done.
      tbb::this_task_arena::isolate([&] {
        tbb::parallel_for(std::size_t(0), whole_chunks, [&](std::size_t c) {
          filtered[c] = filter_chunk(bytes + c * chunk_bytes, chunk_bytes, element_size(type));
        });
      });
      for (std::size_t c = 0; c < whole_chunks; ++c) {
        const hsize_t offset[2] = {static_cast<hsize_t>(written_rows), 0};
        if (H5Dwrite_chunk(dset, H5P_DEFAULT, filtered[c].filter_mask, offset, filtered[c].bytes.size(),
                           filtered[c].bytes.data()) < 0)
          throw OutputException(where() + ": cannot write rows " + std::to_string(written_rows) + ".." +
                                std::to_string(written_rows + chunk_rows - 1) + hdf5_reason());
        written_rows += chunk_rows;
      }
      data = bytes + whole_chunks * chunk_bytes;
      rows -= whole_chunks * chunk_rows;
      if (rows == 0) return;
    }
    Handle fspace(H5Dget_space(dset), H5Sclose);
    const hsize_t start[2] = {static_cast<hsize_t>(written_rows), 0};
    const hsize_t count[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
    Handle mspace(H5Screate_simple(rank, count, nullptr), H5Sclose);
    if (!fspace.valid() || !mspace.valid() ||
        H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
        H5Dwrite(dset, memory_type(type), mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0)
      throw OutputException(where() + ": cannot write rows " + std::to_string(written_rows) + ".." +
                            std::to_string(written_rows + rows - 1) + hdf5_reason());
    written_rows += rows;
  }

  // Buffers rows and writes whole chunks (aligned to chunk boundaries of the dataset).
  void append(const void* data, std::size_t rows) {
    check_open();
    if (rows == 0) return;
    if (data == nullptr) throw OutputException(where() + ": null data for " + std::to_string(rows) + " rows");
    const auto* p = static_cast<const unsigned char*>(data);
    const std::size_t rb = row_bytes();
    while (rows > 0) {
      const std::size_t to_boundary = chunk_rows - (written_rows + buffered_rows) % chunk_rows;
      if (buffered_rows == 0 && rows >= to_boundary) {
        const std::size_t n = to_boundary + (rows - to_boundary) / chunk_rows * chunk_rows;
        write_rows(p, n);
        p += n * rb;
        rows -= n;
      } else {
        const std::size_t take = std::min(rows, to_boundary);
        buffer.insert(buffer.end(), p, p + take * rb);
        buffered_rows += take;
        p += take * rb;
        rows -= take;
        if ((written_rows + buffered_rows) % chunk_rows == 0) flush();
      }
    }
  }

  void flush() {
    if (buffered_rows == 0) return;
    check_open();
    write_rows(buffer.data(), buffered_rows);
    buffered_rows = 0;
    buffer.clear();
  }

  // Flushes and closes the dataset; throws OutputException.
  void close() {
    if (dset < 0) return;
    init_hdf5();
    std::string err;
    try {
      flush();
    } catch (const std::exception& e) {
      err = e.what();
    }
    if (H5Dclose(dset) < 0 && err.empty()) err = where() + ": cannot close" + hdf5_reason();
    dset = -1;
    buffered_rows = 0;
    buffer.clear();
    buffer.shrink_to_fit();
    if (!err.empty()) throw OutputException(err);
  }

  // Closes without flushing (the file is being discarded).
  void discard() noexcept {
    init_hdf5();
    if (dset >= 0) H5Dclose(dset);
    dset = -1;
    buffered_rows = 0;
    buffer.clear();
  }

  // Destructor path: flush and close; keep a failure for Hdf5Writer::close().
  void close_deferring_errors() noexcept {
    if (dset < 0 || !file || file->file < 0) return;
    try {
      close();
    } catch (const std::exception& e) {
      if (file->deferred_error.empty()) file->deferred_error = e.what();
    }
  }
};

AppendableBase::AppendableBase(std::shared_ptr<AppendState> state) : state_(std::move(state)) {}

AppendableBase& AppendableBase::operator=(AppendableBase&& other) noexcept {
  if (this != &other) {
    if (state_) state_->close_deferring_errors();
    state_ = std::move(other.state_);
  }
  return *this;
}

AppendableBase::~AppendableBase() {
  if (state_) state_->close_deferring_errors();
}

std::size_t AppendableBase::rows() const { return state_ ? state_->written_rows + state_->buffered_rows : 0; }
std::size_t AppendableBase::cols() const { return state_ ? state_->cols : 0; }
const std::string& AppendableBase::path() const {
  static const std::string empty;
  return state_ ? state_->path : empty;
}
bool AppendableBase::is_open() const { return state_ && state_->dset >= 0 && state_->file && state_->file->file >= 0; }

void AppendableBase::flush() {
  if (!state_) throw OutputException("appendable dataset is not open");
  state_->flush();
}

void AppendableBase::close() {
  if (!state_) return;
  if (state_->dset >= 0 && state_->file && state_->file->file < 0)
    throw OutputException(state_->where() + ": closed after the file was closed");
  state_->close();
}

void AppendableBase::append_raw(const void* data, std::size_t rows) {
  if (!state_) throw OutputException("appendable dataset is not open");
  state_->append(data, rows);
}

void AppendableBase::append_values_raw(const void* data, std::size_t n_values) {
  if (!state_) throw OutputException("appendable dataset is not open");
  if (n_values % state_->cols != 0)
    throw OutputException(state_->where() + ": " + std::to_string(n_values) + " values is not a multiple of " +
                          std::to_string(state_->cols) + " columns");
  state_->append(data, n_values / state_->cols);
}

}  // namespace hdf5_detail

// ---- Hdf5Writer -----------------------------------------------------------------------------

Hdf5Writer::Hdf5Writer(const std::string& path, Mode mode) : path_(path), mode_(mode) {
  init_hdf5();
  state_ = std::make_shared<hdf5_detail::FileState>();
  state_->display = path;
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0 || H5Zfilter_avail(H5Z_FILTER_SHUFFLE) <= 0)
    throw OutputException(path + ": the HDF5 library lacks the deflate or shuffle filter");
  Handle fapl = file_access_plist();
  if (mode == Mode::Create) {
    // A name unique to this run (io/output_file.h), created exclusively: a second run writing
    // the same PATH gets its own temporary and never truncates this one.
    tmp_path_ = register_temporary(path);
    state_->file = H5Fcreate(tmp_path_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get());
    if (state_->file < 0) {
      const std::string reason = hdf5_reason();
      discard_temporary(tmp_path_);  // H5Fcreate can fail after creating an empty file (disk full)
      throw OutputException(path + ": cannot create file " + tmp_path_ + reason);
    }
  } else {
    tmp_path_ = path;
    const std::string problem = input_file_problem(path);
    if (problem == "no such file") throw InvalidInputException(path + ": file not found");
    if (!problem.empty()) throw InvalidInputException(path + ": " + problem);
    const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
    if (is_hdf5 == 0) throw InvalidInputException(path + ": not an HDF5 file");
    if (is_hdf5 < 0) throw InvalidInputException(path + ": cannot open file" + hdf5_reason());
    state_->file = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get());
    if (state_->file < 0) throw OutputException(path + ": cannot open file for writing" + hdf5_reason());
  }
}

Hdf5Writer::~Hdf5Writer() { close_quietly(); }

Hdf5Writer::Hdf5Writer(Hdf5Writer&& o) noexcept
    : path_(std::move(o.path_)),
      tmp_path_(std::move(o.tmp_path_)),
      mode_(o.mode_),
      state_(std::move(o.state_)),
      base_(std::move(o.base_)) {}

Hdf5Writer& Hdf5Writer::operator=(Hdf5Writer&& o) noexcept {
  if (this != &o) {
    close_quietly();
    path_ = std::move(o.path_);
    tmp_path_ = std::move(o.tmp_path_);
    mode_ = o.mode_;
    state_ = std::move(o.state_);
    base_ = std::move(o.base_);
  }
  return *this;
}

bool Hdf5Writer::is_open() const { return state_ && state_->file >= 0; }

void Hdf5Writer::close_quietly() noexcept {
  if (!state_ || state_->file < 0) return;
  init_hdf5();
  for (auto& weak : state_->appendables) {
    if (auto a = weak.lock()) {
      if (mode_ == Mode::Edit)
        a->close_deferring_errors();
      else
        a->discard();
    }
  }
  state_->appendables.clear();
  H5Fclose(state_->file);
  H5Eclear2(H5E_DEFAULT);
  state_->file = -1;
  if (mode_ == Mode::Create) discard_temporary(tmp_path_);
}

void Hdf5Writer::close() {
  if (!state_ || state_->file < 0) return;
  init_hdf5();
  std::string err;
  for (auto& weak : state_->appendables) {
    if (auto a = weak.lock()) {
      try {
        a->close();
      } catch (const std::exception& e) {
        if (err.empty()) err = e.what();
      }
    }
  }
  state_->appendables.clear();
  if (err.empty()) err = state_->deferred_error;
  const herr_t r = H5Fclose(state_->file);
  state_->file = -1;
  if (r < 0 && err.empty()) err = path_ + ": cannot close file" + hdf5_reason();
  H5Eclear2(H5E_DEFAULT);
  if (!err.empty()) {
    if (mode_ == Mode::Create) discard_temporary(tmp_path_);
    throw OutputException(err);
  }
  if (mode_ == Mode::Create) commit_temporary(tmp_path_, path_);
}

void Hdf5Writer::check_values(const std::string& path, std::size_t n_values, std::size_t cols) const {
  if (cols == 0 || n_values % cols != 0)
    throw OutputException(path_ + ": dataset " + resolve(path) + ": " + std::to_string(n_values) +
                          " values is not a multiple of " + std::to_string(cols) + " columns");
}

namespace {

void require_open(const std::shared_ptr<hdf5_detail::FileState>& state, const std::string& path,
                  const std::string& what) {
  init_hdf5();
  if (!state || state->file < 0)
    throw OutputException((state ? state->display : std::string("HDF5 file")) + ": " + what +
                          " written after the file was closed");
  (void)path;
}

// Removes an existing dataset at p so that it can be written again; refuses to remove a group.
void prepare_replace(hid_t file, const std::string& display, const std::string& p) {
  if (!link_exists(file, p)) return;
  if (object_type(file, p) != H5I_DATASET)
    throw OutputException(display + ": " + p + " exists and is not a dataset");
  if (H5Ldelete(file, p.c_str(), H5P_DEFAULT) < 0)
    throw OutputException(display + ": cannot replace dataset " + p + hdf5_reason());
}

// Creates dataset p of `type` (rank 1 or 2; dims, maxdims and chunk hold `rank` values),
// chunked, with shuffle + deflate unless `filtered` is false. `where` names the dataset in messages.
Handle create_dataset(hid_t file, const std::string& where, const std::string& p, ElementType type, int rank,
                      const hsize_t* dims, const hsize_t* maxdims, const hsize_t* chunk, bool filtered = true) {
  Handle space(H5Screate_simple(rank, dims, maxdims), H5Sclose);
  Handle dcpl = filtered ? dataset_create_plist(rank, chunk) : Handle(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!filtered && dcpl.valid() && H5Pset_chunk(dcpl.get(), rank, chunk) < 0) dcpl = Handle();
  Handle lcpl = link_create_plist();
  if (!space.valid() || !dcpl.valid() || !lcpl.valid())
    throw OutputException(where + ": cannot set up the dataset" + hdf5_reason());
  Handle dset(H5Dcreate2(file, p.c_str(), file_type(type), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
              H5Dclose);
  if (!dset.valid()) throw OutputException(where + ": cannot create" + hdf5_reason());
  return dset;
}

}  // namespace

void Hdf5Writer::write_dataset_raw(const std::string& path, ElementType type, const void* data, std::size_t rows,
                                   std::size_t cols) {
  const std::string p = resolve(path);
  require_open(state_, p, "dataset " + p);
  const std::string where = path_ + ": dataset " + p;
  if (cols == 0) throw OutputException(where + ": cols must be at least 1");
  if (rows > 0 && data == nullptr) throw OutputException(where + ": null data for " + std::to_string(rows) + " rows");
  if (p == "/") throw OutputException(path_ + ": a dataset cannot be the root group");
  const hid_t file = state_->file;
  prepare_replace(file, path_, p);

  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  const hsize_t maxdims[2] = {rows == 0 ? H5S_UNLIMITED : static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  const std::size_t row_bytes = cols * element_size(type);
  const std::size_t chunk_rows =
      std::max<std::size_t>(1, std::min({rows, kMaxChunkRows, kMaxChunkBytes / row_bytes}));
  const hsize_t chunk[2] = {static_cast<hsize_t>(chunk_rows), static_cast<hsize_t>(cols)};

  Handle dset = create_dataset(file, where, p, type, rank, dims, maxdims, chunk);
  if (rows > 0 && H5Dwrite(dset.get(), memory_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw OutputException(where + ": cannot write" + hdf5_reason());
  if (!dset.close()) throw OutputException(where + ": cannot close" + hdf5_reason());
}

hdf5_detail::AppendableBase Hdf5Writer::create_appendable_raw(const std::string& path, ElementType type,
                                                              std::size_t cols, std::size_t chunk_rows,
                                                              Compression compression) {
  const std::string p = resolve(path);
  require_open(state_, p, "dataset " + p);
  const std::string where = path_ + ": dataset " + p;
  if (cols == 0) throw OutputException(where + ": cols must be at least 1");
  if (p == "/") throw OutputException(path_ + ": a dataset cannot be the root group");
  chunk_rows = std::max<std::size_t>(1, chunk_rows);
  const hid_t file = state_->file;
  prepare_replace(file, path_, p);

  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {0, static_cast<hsize_t>(cols)};
  const hsize_t maxdims[2] = {H5S_UNLIMITED, static_cast<hsize_t>(cols)};
  const hsize_t chunk[2] = {static_cast<hsize_t>(chunk_rows), static_cast<hsize_t>(cols)};
  const bool filtered = compression == Compression::Deflate;
  const hid_t dset = create_dataset(file, where, p, type, rank, dims, maxdims, chunk, filtered).release();

  auto st = std::make_shared<hdf5_detail::AppendState>();
  st->filtered = filtered;
  st->file = state_;
  st->dset = dset;
  st->type = type;
  st->path = p;
  st->cols = cols;
  st->chunk_rows = chunk_rows;
  // Forget appendables that are already gone, then register this one.
  auto& list = state_->appendables;
  list.erase(std::remove_if(list.begin(), list.end(),
                            [](const std::weak_ptr<hdf5_detail::AppendState>& w) {
                              auto a = w.lock();
                              return !a || a->dset < 0;
                            }),
             list.end());
  list.push_back(st);
  return hdf5_detail::AppendableBase(std::move(st));
}

namespace {

// Opens `object` (created as a group if missing) for attribute writing, and deletes an
// existing attribute `name`.
Handle open_for_attribute(hid_t file, const std::string& display, const std::string& object,
                          const std::string& name) {
  if (!link_exists(file, object)) {
    Handle lcpl = link_create_plist();
    Handle g(H5Gcreate2(file, object.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw OutputException(display + ": cannot create group " + object + hdf5_reason());
  }
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) throw OutputException(display + ": cannot open " + object + hdf5_reason());
  const htri_t exists = H5Aexists(obj.get(), name.c_str());
  if (exists < 0 || (exists > 0 && H5Adelete(obj.get(), name.c_str()) < 0))
    throw OutputException(display + ": cannot replace " + attribute_name(object, name) + hdf5_reason());
  return obj;
}

void write_scalar_attribute(hid_t file, const std::string& display, const std::string& object,
                            const std::string& name, hid_t stored_type, hid_t mem_type, const void* value) {
  const std::string o = normalize(object);
  Handle obj = open_for_attribute(file, display, o, name);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle acpl(H5Pcreate(H5P_ATTRIBUTE_CREATE), H5Pclose);
  H5Pset_char_encoding(acpl.get(), H5T_CSET_UTF8);
  Handle attr(H5Acreate2(obj.get(), name.c_str(), stored_type, space.get(), acpl.get(), H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), mem_type, value) < 0 || !attr.close())
    throw OutputException(display + ": cannot write " + attribute_name(o, name) + hdf5_reason());
}

}  // namespace

void Hdf5Writer::write_attribute(const std::string& object, const std::string& name, const std::string& value) {
  require_open(state_, object, "attribute " + name);
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.valid() || H5Tset_size(type.get(), value.size() + 1) < 0 ||
      H5Tset_strpad(type.get(), H5T_STR_NULLTERM) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    throw OutputException(path_ + ": cannot write " + attribute_name(resolve(object), name) + hdf5_reason());
  write_scalar_attribute(state_->file, path_, resolve(object), name, type.get(), type.get(), value.c_str());
}

void Hdf5Writer::write_attribute(const std::string& object, const std::string& name, double value) {
  require_open(state_, object, "attribute " + name);
  write_scalar_attribute(state_->file, path_, resolve(object), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void Hdf5Writer::write_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  require_open(state_, object, "attribute " + name);
  write_scalar_attribute(state_->file, path_, resolve(object), name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

bool Hdf5Writer::has(const std::string& path) const {
  return state_ && state_->file >= 0 && link_exists(state_->file, resolve(path));
}

void Hdf5Writer::remove(const std::string& path) {
  const std::string p = resolve(path);
  require_open(state_, p, "removal of " + p);
  if (p == "/") throw OutputException(path_ + ": the root group cannot be removed");
  if (!link_exists(state_->file, p)) return;
  if (H5Ldelete(state_->file, p.c_str(), H5P_DEFAULT) < 0)
    throw OutputException(path_ + ": cannot remove " + p + hdf5_reason());
}

std::string Hdf5Writer::prepare_link(const std::string& link_path) {
  const std::string p = resolve(link_path);
  require_open(state_, p, "link " + p);
  if (p == "/") throw OutputException(path_ + ": the root group cannot be a link");
  if (link_exists(state_->file, p) && H5Ldelete(state_->file, p.c_str(), H5P_DEFAULT) < 0)
    throw OutputException(path_ + ": cannot replace link " + p + hdf5_reason());
  return p;
}

void Hdf5Writer::write_external_link(const std::string& link_path, const std::string& target_file,
                                     const std::string& target_object) {
  const std::string p = prepare_link(link_path);
  Handle lcpl = link_create_plist();
  if (H5Lcreate_external(target_file.c_str(), normalize(target_object).c_str(), state_->file, p.c_str(),
                         lcpl.get(), H5P_DEFAULT) < 0)
    throw OutputException(path_ + ": cannot create link " + p + " -> " + target_file + hdf5_reason());
}

void Hdf5Writer::set_base_group(const std::string& group) { base_ = normalize(group) == "/" ? "" : normalize(group); }

std::string Hdf5Writer::resolve(const std::string& path) const { return resolve_in_base(base_, path); }

void Hdf5Writer::write_soft_link(const std::string& link_path, const std::string& target_path) {
  const std::string p = prepare_link(link_path);
  Handle lcpl = link_create_plist();
  if (H5Lcreate_soft(normalize(target_path).c_str(), state_->file, p.c_str(), lcpl.get(), H5P_DEFAULT) < 0)
    throw OutputException(path_ + ": cannot create link " + p + " -> " + normalize(target_path) + hdf5_reason());
}

}  // namespace rsym
