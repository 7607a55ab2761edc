// Writing a whole file so that readers see the old file or the new one, never a part.
#pragma once
#include <filesystem>
#include <functional>
#include <vector>

namespace glint {

// Writes `bytes` to a temporary file in `path`'s directory (mkstemp), fsyncs it, then renames it
// over `path`, keeping an existing file's permission bits (a new file: 0644). On any failure the
// temporary file is removed, an existing `path` is left as it was, and glint::Error(path, "",
// message, ErrorKind::Io) is thrown; SIGINT, SIGTERM and SIGHUP during the write remove it too.
// A symbolic link is followed and its target replaced (in the target's directory); a character
// device (/dev/null) is written through, never renamed over; a directory, FIFO or other special
// file is refused.
// `whileTemporary` (for tests) runs once the temporary file holds the data, before the rename.
void writeFileAtomically(const std::filesystem::path& path, const std::vector<unsigned char>& bytes,
                         const std::function<void()>& whileTemporary = {});

}  // namespace glint
