#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace fg {
namespace {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// The pid in a temporary's name "<final>.tmp-<pid>-<n>", or 0 if `name` is not one.
long temporary_owner(const std::string& name) {
  const size_t at = name.rfind(".tmp-");
  if (at == std::string::npos) return 0;
  char* end = nullptr;
  const long pid = std::strtol(name.c_str() + at + 5, &end, 10);
  return end && *end == '-' ? pid : 0;
}

// Removes the temporaries of processes that no longer run (a writer killed mid-write) from
// `folder`, once per folder and process, so that after a crash the next run leaves nothing
// behind. A live process's temporaries (this one's included) are in use and stay.
void remove_stale_temporaries(const std::filesystem::path& folder) {
  static std::mutex mutex;
  static std::set<std::filesystem::path> cleaned;
  {
    const std::lock_guard lock(mutex);
    if (!cleaned.insert(folder).second) return;
  }
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end;
       it.increment(ec)) {
    const long pid = temporary_owner(it->path().filename().string());
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    std::filesystem::remove(it->path(), ignored);
  }
}

void fsync_path(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) {
      throw InputError(path.string() + ": cannot create the folder " + path.parent_path().string() +
                       ": " + ec.message());
    }
  }
  remove_stale_temporaries(path.has_parent_path() ? path.parent_path() : ".");
  const std::filesystem::path tmp = temporary_sibling(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) {
        throw InputError(path.string() + ": cannot write (" + std::strerror(errno) + ")");
      }
      errno = 0;
      write(out);
      out.flush();
      if (!out) {
        // errno of the failed write says which: ENOSPC, EDQUOT, EFBIG, EIO.
        throw InputError(path.string() + ": writing failed: " +
                         (errno ? std::strerror(errno) : "disk full or I/O error"));
      }
    }
    fsync_path(tmp);
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw InputError(path.string() + ": cannot replace the file: " + ec.message());
    if (path.has_parent_path()) fsync_path(path.parent_path());
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  });
}

std::string read_file(const std::filesystem::path& path) {
  // An ifstream opens a folder without complaint and then reads nothing.
  if (std::filesystem::is_directory(path))
    throw InputError(path.string() + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const bool exists = std::filesystem::exists(path);
    throw InputError(path.string() + (exists ? ": cannot be read" : ": no such file"));
  }
  std::string content;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) {
    content.resize(static_cast<size_t>(size));
    in.read(content.data(), size);
    if (in.gcount() != size) throw InputError(path.string() + ": reading failed");
  } else {
    std::ostringstream ss;  // a pipe or /proc file reports no size: read as a stream
    ss << in.rdbuf();
    content = ss.str();
  }
  return content;
}

}  // namespace fg
