// Crash-safe output: write to a temporary file beside the target, flush, then rename over it, so
// a killed process never leaves a half-written file under the final name.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace fg {

// Calls `write` with a stream onto "<path>.tmp-<pid>-<n>", then fsyncs and renames it to `path`.
// Creates missing parent folders. On any failure (the callback throws, the disk is full, the
// folder is not writable) the temporary file is removed, `path` keeps its earlier content, and
// an InputError naming `path` is thrown (the callback's own exception is rethrown as is).
// The first write into a folder also removes the temporaries there of processes that no longer
// run (killed mid-write), so a crash leaves no stray file once the next run writes there.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

// Same, for a ready string (binary-safe).
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// Reads a whole file; throws InputError naming `path` if it is missing or unreadable.
std::string read_file(const std::filesystem::path& path);

}  // namespace fg
