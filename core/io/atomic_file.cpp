#include "core/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>

#include "core/error.hpp"

namespace fg {
namespace {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  return path.string() + ".tmp-" + unique_process_tag();
}

// Removes the temporaries of this host's processes that no longer run (a writer killed
// mid-write) from `folder`, once per folder and process, so that after a crash the next run
// leaves nothing behind. A live process's temporaries (this one's included) are in use and stay;
// another host's are never touched (on shared storage its pid means nothing here).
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
    const std::string name = it->path().filename().string();
    const size_t at = name.rfind(".tmp-");
    if (at == std::string::npos || !names_dead_local_process(name.substr(at + 5))) continue;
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

const std::string& host_tag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return std::string("host");
    std::string out;
    for (const char* c = name; *c && out.size() < 64; ++c) {
      const bool plain = std::isalnum(static_cast<unsigned char>(*c)) || *c == '.' || *c == '_';
      out += plain ? *c : '_';  // '-' separates the host from the pid in a tag
    }
    return out;
  }();
  return tag;
}

std::string unique_process_tag() {
  static std::atomic<unsigned> counter{0};
  return host_tag() + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

bool names_dead_local_process(const std::string& tag) {
  // "<host>-<pid>-<n>", read from the right: the host part holds no '-'.
  const size_t last = tag.rfind('-');
  if (last == std::string::npos || last == 0) return false;
  const size_t dash = tag.rfind('-', last - 1);
  if (dash == std::string::npos || tag.compare(0, dash, host_tag()) != 0 ||
      dash != host_tag().size())
    return false;
  char* end = nullptr;
  const long pid = std::strtol(tag.c_str() + dash + 1, &end, 10);
  if (end != tag.c_str() + last || pid <= 0 || pid == ::getpid()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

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

std::uintmax_t max_input_bytes() {
  if (const char* text = std::getenv("FACEGRAPH_MAX_INPUT_BYTES")) {
    char* end = nullptr;
    const unsigned long long value = std::strtoull(text, &end, 10);
    if (end != text && *end == '\0' && value > 0) return value;
  }
  return std::uintmax_t{1} << 30;
}

namespace {

const char* special_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The checks of check_input_file on a stat result.
void check_input_stat(const std::filesystem::path& path, const struct stat& st) {
  if (S_ISDIR(st.st_mode)) throw InputError(path.string() + ": is a folder, not a file");
  if (!S_ISREG(st.st_mode))
    throw InputError(path.string() + ": is " + special_kind(st.st_mode) +
                     ", not a regular file; facegraph reads only regular files");
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_input_bytes())
    throw InputError(path.string() + ": " + std::to_string(size) + " bytes, more than the " +
                     std::to_string(max_input_bytes()) +
                     "-byte limit for an input file (FACEGRAPH_MAX_INPUT_BYTES raises it)");
}

[[noreturn]] void throw_missing(const std::filesystem::path& path, int error) {
  std::error_code ec;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec)))
    throw InputError(path.string() + ": a symbolic link to '" +
                     std::filesystem::read_symlink(path, ec).string() + "', which does not exist");
  throw InputError(path.string() + (error == ENOENT ? ": no such file"
                                                    : ": cannot be read (" +
                                                          std::string(std::strerror(error)) + ")"));
}

}  // namespace

void check_input_file(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw_missing(path, errno);
  check_input_stat(path, st);
}

std::string read_file(const std::filesystem::path& path) {
  std::string content;
  read_file_into(path, content);
  return content;
}

void read_file_into(const std::filesystem::path& path, std::string& content) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the checks run on the opened file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw_missing(path, errno);
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw_missing(path, errno);
  check_input_stat(path, st);
  content.resize(static_cast<size_t>(st.st_size));
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t got = ::read(fd, content.data() + done, content.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path.string() + ": reading failed: " + std::strerror(errno));
    if (got == 0) break;  // shrank while being read
    done += static_cast<size_t>(got);
  }
  content.resize(done);
}

}  // namespace fg
