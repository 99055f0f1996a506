// Questions about paths that never throw: a path that cannot be examined (missing, no
// permission, a broken link) is simply not a folder or not a file.
#pragma once

#include <filesystem>

namespace brhpo {

// True when path names a folder (following links).
bool IsDir(const std::filesystem::path& path);

// True when path names a regular file (following links).
bool IsFile(const std::filesystem::path& path);

}  // namespace brhpo
