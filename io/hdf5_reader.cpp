// Reading side of io/hdf5_file.h: Hdf5Reader.
#include "io/hdf5_file.h"

#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "io/hdf5_internal.h"
#include "io/input_file.h"
#include "kernels/errors.h"

namespace rsym {

using namespace hdf5_internal;

// ---- Hdf5Reader -----------------------------------------------------------------------------

Hdf5Reader::Hdf5Reader(const std::string& path) : path_(path) {
  init_hdf5();
  const std::string problem = input_file_problem(path);
  if (problem == "no such file") throw InvalidInputException(path + ": file not found");
  if (problem == "is a directory") throw InvalidInputException(path + ": is a directory, not an HDF5 file");
  if (!problem.empty()) throw InvalidInputException(path + ": " + problem);
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) throw InvalidInputException(path + ": not an HDF5 file");
  if (is_hdf5 < 0) throw InvalidInputException(path + ": cannot open file" + hdf5_reason());
  Handle fapl = file_access_plist();
  // Reading does not need the version bounds; they only constrain objects we create.
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_EARLIEST, H5F_LIBVER_LATEST);
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
  if (file_ < 0) throw InvalidInputException(path + ": cannot open file" + hdf5_reason());
}

Hdf5Reader::~Hdf5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

Hdf5Reader::Hdf5Reader(Hdf5Reader&& o) noexcept
    : path_(std::move(o.path_)), file_(std::exchange(o.file_, -1)), base_(std::move(o.base_)) {}

Hdf5Reader& Hdf5Reader::operator=(Hdf5Reader&& o) noexcept {
  if (this != &o) {
    if (file_ >= 0) H5Fclose(file_);
    path_ = std::move(o.path_);
    file_ = std::exchange(o.file_, -1);
    base_ = std::move(o.base_);
  }
  return *this;
}

namespace {

Handle open_dataset(hid_t file, const std::string& display, const std::string& p) {
  if (file < 0) throw InvalidInputException(display + ": file is not open");
  if (!link_exists(file, p)) throw InvalidInputException(display + ": dataset " + p + " not found");
  if (object_type(file, p) != H5I_DATASET) throw InvalidInputException(display + ": " + p + " is not a dataset");
  Handle d(H5Dopen2(file, p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw InvalidInputException(display + ": cannot open dataset " + p + hdf5_reason());
  return d;
}

Handle open_attribute(hid_t file, const std::string& display, const std::string& o, const std::string& name) {
  if (file < 0) throw InvalidInputException(display + ": file is not open");
  if (!link_exists(file, o)) throw InvalidInputException(display + ": object " + o + " not found");
  Handle obj(H5Oopen(file, o.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) throw InvalidInputException(display + ": cannot open " + o + hdf5_reason());
  if (H5Aexists(obj.get(), name.c_str()) <= 0)
    throw InvalidInputException(display + ": " + attribute_name(o, name) + " not found");
  Handle attr(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) throw InvalidInputException(display + ": cannot open " + attribute_name(o, name) + hdf5_reason());
  Handle space(H5Aget_space(attr.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    throw InvalidInputException(display + ": " + attribute_name(o, name) + " is not a scalar");
  return attr;
}

// The extent of a dataset's dataspace, one entry per dimension (none for a scalar).
std::vector<hsize_t> dataspace_dims(const Handle& space, const std::string& display, const std::string& p) {
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw InvalidInputException(display + ": cannot read the shape of dataset " + p + hdf5_reason());
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
    throw InvalidInputException(display + ": cannot read the shape of dataset " + p + hdf5_reason());
  return dims;
}

H5T_class_t attribute_class(const Handle& attr) {
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  return H5Tget_class(type.get());
}

}  // namespace

bool Hdf5Reader::has(const std::string& path) const { return file_ >= 0 && link_exists(file_, resolve(path)); }

bool Hdf5Reader::has_attribute(const std::string& object, const std::string& name) const {
  const std::string o = resolve(object);
  if (file_ < 0 || !link_exists(file_, o)) return false;
  Handle obj(H5Oopen(file_, o.c_str(), H5P_DEFAULT), H5Oclose);
  return obj.valid() && H5Aexists(obj.get(), name.c_str()) > 0;
}

std::vector<std::size_t> Hdf5Reader::shape(const std::string& path) const {
  const std::string p = resolve(path);
  Handle d = open_dataset(file_, path_, p);
  Handle space(H5Dget_space(d.get()), H5Sclose);
  const std::vector<hsize_t> dims = dataspace_dims(space, path_, p);
  return std::vector<std::size_t>(dims.begin(), dims.end());
}

std::size_t Hdf5Reader::element_count(const std::string& path) const {
  const std::string p = resolve(path);
  Handle d = open_dataset(file_, path_, p);
  Handle space(H5Dget_space(d.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) throw InvalidInputException(path_ + ": cannot read the shape of dataset " + p + hdf5_reason());
  if (n == 0) return 0;
  // A dataset's declared shape is not bounded by its storage (unwritten chunks and unallocated
  // data read as the fill value), so a damaged or hostile file could make read() allocate
  // without limit, or return fill values as if they had been written. rsym writes every chunk
  // of every dataset it declares, so a chunk missing from the file means damage.
  Handle dcpl(H5Dget_create_plist(d.get()), H5Pclose);
  if (!dcpl.valid()) throw InvalidInputException(path_ + ": cannot read the layout of dataset " + p + hdf5_reason());
  if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
    const std::vector<hsize_t> dims = dataspace_dims(space, path_, p);
    std::vector<hsize_t> chunk(dims.size());
    const int rank = static_cast<int>(dims.size());
    if (rank == 0 || H5Pget_chunk(dcpl.get(), rank, chunk.data()) != rank)
      throw InvalidInputException(path_ + ": cannot read the chunks of dataset " + p + hdf5_reason());
    long double expected = 1;
    for (int i = 0; i < rank; ++i) {
      if (chunk[i] == 0) throw InvalidInputException(path_ + ": dataset " + p + " has a chunk of size 0");
      expected *= static_cast<long double>((dims[i] + chunk[i] - 1) / chunk[i]);
    }
    hsize_t stored_chunks = 0;
    if (H5Dget_num_chunks(d.get(), space.get(), &stored_chunks) < 0)
      throw InvalidInputException(path_ + ": cannot count the chunks of dataset " + p + hdf5_reason());
    if (static_cast<long double>(stored_chunks) < expected)
      throw InvalidInputException(path_ + ": dataset " + p + " stores " + std::to_string(stored_chunks) + " of its " +
                                  std::to_string(static_cast<long long>(expected)) + " chunks (the file is damaged)");
  }
  // Deflate expands at most ~1032:1, so no dataset rsym writes holds more than 2048 bytes (of up
  // to 8 per value) per stored byte; anything larger is refused before allocating. The bound is
  // the dataset's own storage, not the file's size, so it also holds for a dataset reached
  // through an external link.
  const long double stored_bytes = static_cast<long double>(H5Dget_storage_size(d.get()));
  const long double declared_bytes = static_cast<long double>(n) * 8;
  if (declared_bytes > 2048.0L * stored_bytes + 65536.0L)
    throw InvalidInputException(path_ + ": dataset " + p + " declares " + std::to_string(n) +
                                " values, more than its " + std::to_string(static_cast<long long>(stored_bytes)) +
                                " stored bytes can hold");
  return static_cast<std::size_t>(n);
}

void Hdf5Reader::read_raw(const std::string& path, ElementType type, void* out, std::size_t count) const {
  const std::string p = resolve(path);
  Handle d = open_dataset(file_, path_, p);
  Handle stored(H5Dget_type(d.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(stored.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT)
    throw InvalidInputException(path_ + ": dataset " + p + " is not numeric");
  Handle space(H5Dget_space(d.get()), H5Sclose);
  if (static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())) != count)
    throw InvalidInputException(path_ + ": dataset " + p + " changed size while being read");
  if (count == 0) return;
  if (H5Dread(d.get(), memory_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
    throw InvalidInputException(path_ + ": cannot read dataset " + p + hdf5_reason());
}

std::string Hdf5Reader::read_string_attribute(const std::string& object, const std::string& name) const {
  const std::string o = resolve(object);
  Handle attr = open_attribute(file_, path_, o, name);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw InvalidInputException(path_ + ": " + attribute_name(o, name) + " is not a string");
  const std::string fail = path_ + ": cannot read " + attribute_name(o, name);
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* buf = nullptr;
    if (H5Aread(attr.get(), mem.get(), &buf) < 0) throw InvalidInputException(fail + hdf5_reason());
    std::string s = buf != nullptr ? std::string(buf) : std::string();
    if (buf != nullptr) H5free_memory(buf);
    return s;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::vector<char> buf(size + 1, '\0');
  if (H5Aread(attr.get(), type.get(), buf.data()) < 0) throw InvalidInputException(fail + hdf5_reason());
  std::string s(buf.data(), strnlen(buf.data(), size));
  if (H5Tget_strpad(type.get()) == H5T_STR_SPACEPAD)
    while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

double Hdf5Reader::read_double_attribute(const std::string& object, const std::string& name) const {
  const std::string o = resolve(object);
  Handle attr = open_attribute(file_, path_, o, name);
  const H5T_class_t cls = attribute_class(attr);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    throw InvalidInputException(path_ + ": " + attribute_name(o, name) + " is not a number");
  double v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    throw InvalidInputException(path_ + ": cannot read " + attribute_name(o, name) + hdf5_reason());
  return v;
}

std::int64_t Hdf5Reader::read_int_attribute(const std::string& object, const std::string& name) const {
  const std::string o = resolve(object);
  Handle attr = open_attribute(file_, path_, o, name);
  if (attribute_class(attr) != H5T_INTEGER)
    throw InvalidInputException(path_ + ": " + attribute_name(o, name) + " is not an integer");
  std::int64_t v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &v) < 0)
    throw InvalidInputException(path_ + ": cannot read " + attribute_name(o, name) + hdf5_reason());
  return v;
}

void Hdf5Reader::set_base_group(const std::string& group) { base_ = normalize(group) == "/" ? "" : normalize(group); }

// Every read names its object through here, so this is also where a thread's first read
// switches HDF5's error printing off (init_hdf5).
std::string Hdf5Reader::resolve(const std::string& path) const {
  init_hdf5();
  return resolve_in_base(base_, path);
}

}  // namespace rsym
