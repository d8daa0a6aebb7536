#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace fg {
namespace {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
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
  const std::filesystem::path tmp = temporary_sibling(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) {
        throw InputError(path.string() + ": cannot write (" + std::strerror(errno) + ")");
      }
      write(out);
      out.flush();
      if (!out) {
        throw InputError(path.string() + ": writing failed (disk full or I/O error)");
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
