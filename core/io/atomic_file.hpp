// Crash-safe output: write to a temporary file beside the target, flush, then rename over it, so
// a killed process never leaves a half-written file under the final name.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace fg {

// This host's name as temporary names carry it: gethostname() with every character other than
// letters, digits, '.' and '_' replaced by '_' (so it holds no '-'), at most 64 characters.
const std::string& host_tag();

// "<host>-<pid>-<n>", unique to this call on this host: names a temporary file or folder so that
// a sweep on shared storage can tell this host's (whose pids it can check) from another's.
std::string unique_process_tag();

// True if `tag` is a unique_process_tag() of a process of this host that no longer runs; false
// for another host's tag, a live process's, this process's own and anything else.
bool names_dead_local_process(const std::string& tag);

// Calls `write` with a stream onto "<path>.tmp-<host>-<pid>-<n>", then fsyncs and renames it to
// `path`.
// Creates missing parent folders. On any failure (the callback throws, the disk is full, the
// folder is not writable) the temporary file is removed, `path` keeps its earlier content, and
// an InputError naming `path` is thrown (the callback's own exception is rethrown as is).
// The first write into a folder also removes the temporaries there of this host's processes that
// no longer run (killed mid-write), so a crash leaves no stray file once the next run writes
// there; another host's temporaries on shared storage are left alone.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

// Same, for a ready string (binary-safe).
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// The largest input file a reader takes: FACEGRAPH_MAX_INPUT_BYTES if set (bytes), else 1 GiB.
// Bigger files are refused before anything is read, so a sparse giant cannot exhaust memory.
std::uintmax_t max_input_bytes();

// Throws InputError naming `path` unless it is a regular file (after symbolic links) of at most
// max_input_bytes(): a FIFO, a device, a socket, a folder, a dangling link or a giant is refused
// at once, without opening it for a blocking read. For readers that open the file themselves
// (tinygltf, assimp).
void check_input_file(const std::filesystem::path& path);

// Reads a whole file after check_input_file's checks (made on the opened file, so it cannot be
// swapped in between); throws InputError naming `path` if it is missing, unreadable or refused.
std::string read_file(const std::filesystem::path& path);
// The same into `content`, reusing its capacity: a reader of many files keeps one buffer, where a
// fresh one costs a page fault per 4 KB (about 2 ms per MB on the 2-core VMs; more than parsing).
void read_file_into(const std::filesystem::path& path, std::string& content);

}  // namespace fg
