// Shared part of the HDF5 layer (io/hdf5_internal.h): library start-up, error-stack messages,
// element-type mapping, path helpers and property lists.
#include "io/hdf5_internal.h"

#include <cctype>

namespace rsym::hdf5_internal {

void init_hdf5() {
  static const bool done = [] {
    // No library shutdown at exit(): a file whose close failed (disk full) stays in HDF5's
    // identifier table, and H5_term_library crashes closing it again. Every file rsym opens is
    // closed explicitly, so nothing is left for the shutdown to flush.
    H5dont_atexit();
    H5open();
    return true;
  }();
  (void)done;
  // We build our own one-line messages. The automatic printing of HDF5's error stack is a
  // per-thread setting in a thread-safe build (Debian's is one), and the serial writer node
  // runs on whichever worker thread is free, so each thread switches it off on its first call.
  thread_local const bool quiet = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)quiet;
}

namespace {

// H5Ewalk2 callback: the innermost error (n == 0) as "minor message: description" into
// *data (a std::string).
herr_t walk_innermost(unsigned n, const H5E_error2_t* err, void* data) {
  if (n == 0 && err != nullptr) {
    auto* out = static_cast<std::string*>(data);
    char minor[160] = {0};
    H5E_type_t type;
    if (H5Eget_msg(err->min_num, &type, minor, sizeof minor) > 0) *out = minor;
    std::string desc = err->desc != nullptr ? err->desc : "";
    // System errors: keep only the OS message ("No such file or directory").
    const std::string tag = "error message = '";
    const std::size_t at = desc.find(tag);
    if (at != std::string::npos) {
      const std::size_t begin = at + tag.size();
      desc = desc.substr(begin, desc.find('\'', begin) - begin);
    }
    auto lower = [](std::string t) {
      for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return t;
    };
    if (!desc.empty() && lower(desc).rfind(lower(*out), 0) != 0) {
      if (!out->empty()) *out += ": ";
      *out += desc;
    } else if (!desc.empty()) {
      *out = desc;
    }
  }
  return 0;
}

}  // namespace

std::string hdf5_reason() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walk_innermost, &s);
  H5Eclear2(H5E_DEFAULT);
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  if (s.size() > 240) s = s.substr(0, 237) + "...";
  if (s.empty()) return "";
  s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return " (HDF5: " + s + ")";
}

std::string normalize(const std::string& path) {
  std::string s = (path.empty() || path[0] != '/') ? "/" + path : path;
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::string resolve_in_base(const std::string& base, const std::string& path) {
  const std::string p = normalize(path);
  if (base.empty()) return p;
  return p == "/" ? base : base + p;
}

// True if every component of the absolute path `p` exists (H5Lexists needs the parents).
bool link_exists(hid_t file, const std::string& p) {
  if (p == "/") return true;
  std::size_t pos = 0;
  while (true) {
    pos = p.find('/', pos + 1);
    const std::string prefix = p.substr(0, pos);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (pos == std::string::npos) return true;
  }
}

H5I_type_t object_type(hid_t file, const std::string& p) {
  Handle obj(H5Oopen(file, p.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) {
    H5Eclear2(H5E_DEFAULT);
    return H5I_BADID;
  }
  return H5Iget_type(obj.get());
}

hid_t file_type(ElementType t) {
  switch (t) {
    case ElementType::Float64: return H5T_IEEE_F64LE;
    case ElementType::Float32: return H5T_IEEE_F32LE;
    case ElementType::Int32: return H5T_STD_I32LE;
    case ElementType::Int64: return H5T_STD_I64LE;
    case ElementType::UInt8: return H5T_STD_U8LE;
  }
  return -1;
}

hid_t memory_type(ElementType t) {
  switch (t) {
    case ElementType::Float64: return H5T_NATIVE_DOUBLE;
    case ElementType::Float32: return H5T_NATIVE_FLOAT;
    case ElementType::Int32: return H5T_NATIVE_INT32;
    case ElementType::Int64: return H5T_NATIVE_INT64;
    case ElementType::UInt8: return H5T_NATIVE_UINT8;
  }
  return -1;
}

std::size_t element_size(ElementType t) {
  switch (t) {
    case ElementType::Float64: return 8;
    case ElementType::Float32: return 4;
    case ElementType::Int32: return 4;
    case ElementType::Int64: return 8;
    case ElementType::UInt8: return 1;
  }
  return 0;
}

Handle file_access_plist() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // Files readable by HDF5 >= 1.8; the 1.8 object format also stores attributes > 64 KiB.
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
#if H5_VERSION_GE(1, 10, 7)
  H5Pset_file_locking(fapl.get(), true, true);  // lock, but work on file systems without locks
#endif
  return fapl;
}

Handle link_create_plist() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8);
  return lcpl;
}

// Chunked, shuffle + deflate.
Handle dataset_create_plist(int rank, const hsize_t* chunk) {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.valid() || H5Pset_chunk(dcpl.get(), rank, chunk) < 0 || H5Pset_shuffle(dcpl.get()) < 0 ||
      H5Pset_deflate(dcpl.get(), kDeflateLevel) < 0)
    return Handle();
  return dcpl;
}

std::string attribute_name(const std::string& object, const std::string& name) {
  return "attribute " + name + " of " + object;
}

}  // namespace rsym::hdf5_internal
