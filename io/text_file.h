// Whole text files written atomically: PATH.tmp, then rename, so PATH is never half written.
#pragma once

#include <string>

namespace rsym {

// Writes `text` to PATH.tmp and renames it to PATH. On failure the .tmp file is removed, an
// existing PATH is left as it was, and OutputException says "PATH: problem".
void write_text_file_atomic(const std::string& path, const std::string& text);

}  // namespace rsym
