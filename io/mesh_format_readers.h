// The per-format readers behind read_mesh() (io-internal; the public API is mesh_reader.h).
// Each read_<format>(data, errors) takes the whole file content and the reporter of this
// file, and returns the mesh or throws through the reporter. The looks_like / has_ functions
// are the content checks read_mesh() chooses the format with.
#pragma once

#include <string_view>

#include "io/mesh_reader.h"

namespace rsym::mesh_reading {

class ErrorReporter;

// off_reader.cpp. Whether `word` has the form of an OFF keyword (ends in "OFF", 3 to 8
// characters), a supported variant or not (read_off() rejects the unsupported ones).
bool looks_like_off_keyword(std::string_view word);
MeshReadResult read_off(std::string_view text, const ErrorReporter& errors);

// obj_reader.cpp. Whether the first meaningful line starts with an OBJ keyword ("v", "f",
// "o", ...).
bool looks_like_obj(std::string_view text);
MeshReadResult read_obj(std::string_view text, const ErrorReporter& errors);

// ply_reader.cpp: ASCII and both binary byte orders.
MeshReadResult read_ply(std::string_view data, const ErrorReporter& errors);

// stl_reader.cpp. Whether `data` is exactly as long as a binary STL with the triangle count
// of its header (84 + 50 * count bytes), whatever the header's text says.
bool has_binary_stl_size(std::string_view data);
MeshReadResult read_stl_binary(std::string_view data, const ErrorReporter& errors);
MeshReadResult read_stl_ascii(std::string_view text, const ErrorReporter& errors);

}  // namespace rsym::mesh_reading
