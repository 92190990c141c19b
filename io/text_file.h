// Whole text files written atomically: a temporary (io/output_file.h), then rename, so PATH is never half written.
#pragma once

#include <string>

namespace rsym {

// Writes `text` to a temporary and renames it to PATH. On failure the temporary is removed, an
// existing PATH is left as it was, and OutputException says "PATH: problem".
void write_text_file_atomic(const std::string& path, const std::string& text);

}  // namespace rsym
