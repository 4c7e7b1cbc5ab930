// Files that are either complete or absent: written to "<path>.tmp.<pid>" then renamed over `path`,
// so a crash or an error never leaves a half-written map, report or trajectory.
#ifndef MONITOR_COMMON_ATOMIC_FILE_H_
#define MONITOR_COMMON_ATOMIC_FILE_H_

#include <fstream>
#include <functional>
#include <string>

namespace monitor_common {

// Calls write(stream) on a temporary file next to `path`, then renames it to `path`. Throws
// std::runtime_error naming the path when the file cannot be written; the temporary is removed and
// an existing `path` is left untouched.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ofstream&)>& write);

// Same for a binary blob.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace monitor_common

#endif  // MONITOR_COMMON_ATOMIC_FILE_H_
