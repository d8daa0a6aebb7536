// Large buffers filled once (a shot's dense source deltas): asking the kernel for 2 MB pages.
#pragma once

#include <cstddef>

namespace fg {

// Advises the kernel (Linux madvise MADV_HUGEPAGE) that the whole 2 MB pages inside
// [data, data + bytes) should be transparent huge pages; call it before the memory is first
// written. Fresh memory costs a page fault per 4 KB page, about 9 µs each on the 2-core
// development VMs, which made filling a 219 MB matrix slower than computing it. Only a hint:
// nothing happens elsewhere, below 2 MB, or where the kernel declines.
void advise_huge_pages(void* data, std::size_t bytes);

}  // namespace fg
