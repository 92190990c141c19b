// Internal to io/: the shared part of the HDF5 layer behind io/hdf5_file.h. The only header of
// rsym that includes <hdf5.h>; it is included by io/hdf5_common.cpp, io/hdf5_writer.cpp and
// io/hdf5_reader.cpp and by nothing else. See io/hdf5_file.h for errors, threading and paths.
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#include "io/hdf5_file.h"

static_assert(std::is_same<hid_t, std::int64_t>::value,
              "io/hdf5_file.h stores hid_t as std::int64_t (HDF5 >= 1.10)");

namespace rsym::hdf5_internal {

// Chunk limits of datasets written whole (see Hdf5Writer::write_dataset).
constexpr std::size_t kMaxChunkRows = 65536;
constexpr std::size_t kMaxChunkBytes = std::size_t(4) << 20;  // 4 MiB
// Deflate level of every dataset: higher levels make writing much slower and the geodesic
// tables only slightly smaller.
constexpr unsigned kDeflateLevel = 1;

using hdf5_detail::ElementType;

// Opens the library once, and switches off HDF5's own error-stack printing once per calling
// thread; every entry point of the layer calls it (cheap after the first time).
void init_hdf5();

// Innermost error on HDF5's default error stack, as " (HDF5: ...)", or "" if none. Clears it.
std::string hdf5_reason();

// Owns one HDF5 identifier.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      closer_ = o.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && closer_ != nullptr) closer_(id_);
    id_ = -1;
  }
  // Gives up ownership: returns the identifier, which the caller must close.
  hid_t release() { return std::exchange(id_, -1); }
  // Closes and reports whether closing succeeded.
  bool close() {
    if (id_ < 0) return true;
    const herr_t r = closer_(id_);
    id_ = -1;
    return r >= 0;
  }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// An absolute HDF5 path: a leading '/' added if missing, trailing '/' removed ("/" stays).
std::string normalize(const std::string& path);

// `path` (normalized) inside the group `base` ("" or a normalized group path): "/" is the
// group itself.
std::string resolve_in_base(const std::string& base, const std::string& path);

// True if every component of the absolute path `p` exists (H5Lexists needs the parents).
bool link_exists(hid_t file, const std::string& p);

// H5I_DATASET, H5I_GROUP, ... of the object at `p`, or H5I_BADID if it cannot be opened.
H5I_type_t object_type(hid_t file, const std::string& p);

hid_t file_type(ElementType t);    // stored type: little-endian IEEE float or integer
hid_t memory_type(ElementType t);  // native type of the C++ element
std::size_t element_size(ElementType t);  // bytes per element in memory

// File access: HDF5 1.8 object format, strong close degree, file locking where supported.
Handle file_access_plist();
// Link creation: intermediate groups created, UTF-8 link names.
Handle link_create_plist();
// Dataset creation: chunked (rank, chunk), shuffle + deflate kDeflateLevel. Invalid on failure.
Handle dataset_create_plist(int rank, const hsize_t* chunk);

// "attribute NAME of OBJECT", for messages.
std::string attribute_name(const std::string& object, const std::string& name);

}  // namespace rsym::hdf5_internal
