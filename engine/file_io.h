#pragma once
// Bounded reads and atomic writes: every loader reads through ReadFileBounded (a directory, a
// device such as /dev/zero or a file beyond the limit is an Error, never an unbounded read), and
// every writer goes through WriteFileAtomic (unique temporary file beside the target, fsync,
// rename; on failure the old file is untouched and no temporary file is left).
// Messages quote paths and file content through SanitizeUtf8, so they are always valid UTF-8.

#include <cstddef>
#include <string>
#include <string_view>

#include "engine/result.h"

namespace apprentice::engine {

/// The largest file any loader reads (64 MiB; the largest shipped asset is well under 1 MiB).
constexpr size_t kMaxFileBytes = size_t{64} << 20;

/// Reads the whole file at `path`, at most `max_bytes`. Errors name the path: cannot open (with
/// the reason), "is a directory", "is not a regular file" past the limit, "larger than the limit".
Result<std::string> ReadFileBounded(const std::string& path, size_t max_bytes = kMaxFileBytes);

/// Writes `contents` to `path` atomically: a uniquely named temporary file in the same folder,
/// written, fsync'ed, then renamed over `path`. On failure the old file is untouched and the
/// temporary file removed; the Error says which step failed and why (errno).
Status WriteFileAtomic(const std::string& path, std::string_view contents);

/// `text` with every byte sequence that is not valid UTF-8 replaced by U+FFFD and control
/// characters other than tab shown as U+FFFD too, so a message quoting it can be printed and
/// serialised as JSON. Valid UTF-8 comes back unchanged.
std::string SanitizeUtf8(std::string_view text);

/// "1.5 MiB", "64 MiB", "812 bytes": sizes in messages.
std::string FormatBytes(size_t bytes);

}  // namespace apprentice::engine
