#include "core/blas_threads.hpp"

// OpenBLAS's own entry points, weak: null when the BLAS loaded is not OpenBLAS.
extern "C" {
void openblas_set_num_threads(int threads) __attribute__((weak));
int blas_thread_shutdown_() __attribute__((weak));
}

namespace fg {

void keep_blas_on_calling_thread() {
  if (!openblas_set_num_threads) return;
  // One thread first: a later call then runs on its caller and does not start the workers again.
  openblas_set_num_threads(1);
  if (blas_thread_shutdown_) blas_thread_shutdown_();
}

}  // namespace fg
