#include "core/fresh_memory.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace fg {
namespace {

// madvise over the whole `unit`-aligned pages inside [begin, begin + bytes), if any.
[[maybe_unused]] void advise_inside(std::uintptr_t begin, std::size_t bytes, std::uintptr_t unit,
                                    int advice) {
  const std::uintptr_t first = (begin + unit - 1) & ~(unit - 1);
  const std::uintptr_t last = (begin + bytes) & ~(unit - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, advice);
}

}  // namespace

void prepare_fresh_memory([[maybe_unused]] void* data, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__)
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
#if defined(MADV_HUGEPAGE)
  advise_inside(begin, bytes, std::uintptr_t{2} << 20, MADV_HUGEPAGE);
#endif
#if defined(MADV_POPULATE_WRITE)
  static const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  advise_inside(begin, bytes, page, MADV_POPULATE_WRITE);
#endif
#endif
}

}  // namespace fg
