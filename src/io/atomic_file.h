// Writing a whole file so that readers see the old file or the new one, never a part.
#pragma once
#include <filesystem>
#include <vector>

namespace glint {

// Writes `bytes` to a temporary file in `path`'s directory (mkstemp), fsyncs it, then renames it
// over `path`. On any failure the temporary file is removed, an existing `path` is left as it was,
// and glint::Error(path, "", message, ErrorKind::Io) is thrown.
void writeFileAtomically(const std::filesystem::path& path, const std::vector<unsigned char>& bytes);

}  // namespace glint
