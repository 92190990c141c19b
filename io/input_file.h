// The check every input file passes before it is opened: it must be an existing regular file.
// Opening a FIFO blocks until a writer appears and a device such as /dev/zero never ends, so
// the path is only stat()ed until it is known to be regular.
#pragma once

#include <string>

namespace rsym {

// "" for a regular file, else what is wrong, for "FILE: <problem>": "no such file",
// "is a directory", "not a regular file (a FIFO)", "cannot be read: <reason>".
std::string input_file_problem(const std::string& path);

}  // namespace rsym
