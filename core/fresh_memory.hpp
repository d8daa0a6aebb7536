// Large buffers written once in full (a shot's frames as they are read, its dense source deltas):
// made resident in one call instead of a page fault per 4 KB page.
#pragma once

#include <cstddef>

namespace fg {

// Call on fresh memory about to be written in full, before writing it: the whole 2 MB pages
// inside [data, data + bytes) are advised to be transparent huge pages (Linux madvise
// MADV_HUGEPAGE) and the whole range's pages are populated writable at once
// (MADV_POPULATE_WRITE). A first write otherwise faults once per 4 KB page, about 9 µs each on
// the 2-core development VMs: more than parsing an OBJ frame or interpolating it. Only a hint:
// nothing happens where the kernel lacks these or declines, or on other systems.
void prepare_fresh_memory(void* data, std::size_t bytes);

// The same over the whole storage of a freshly sized Eigen matrix about to be written in full.
template <class Matrix>
void prepare_fresh_matrix(Matrix& M) {
  prepare_fresh_memory(M.data(),
                       static_cast<std::size_t>(M.size()) * sizeof(typename Matrix::Scalar));
}

}  // namespace fg
