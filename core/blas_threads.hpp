// The BLAS (CHOLMOD's supernodal kernels) runs on the thread that calls it: facegraph
// parallelises across regions, frames and nodes itself.
#pragma once

namespace fg {

// Call once at the start of a program. With OpenBLAS's threaded build (Debian's
// libopenblas0-pthread, needed because its serial build is not safe to call from several threads
// at once), its worker threads, started when the library loads, otherwise spin in sched_yield for
// about 2^28 cycles (~0.1 s) after start-up and after every call, taking a core from the work:
// this sets one BLAS thread and stops the workers. Nothing happens with another BLAS.
void keep_blas_on_calling_thread();

}  // namespace fg
