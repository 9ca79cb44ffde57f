// Process-wide runtime settings for LibTorch programs on small CPU machines: one bound on
// LibTorch's OpenMP threads and OpenBLAS's pthreads together, and an allocator that keeps memory.
#pragma once

#include <string>

namespace sage {

struct RuntimeReport {
  int torch_threads = 0;
  int blas_threads = 0;  // -1 when the BLAS in use has no thread control
  bool cuda_available = false;
  std::string summary() const;
};

// threads <= 0 means: the number of cores. Call once at the start of main, before any tensor
// work. Sets LibTorch intra-op and inter-op threads, OpenBLAS threads (LibTorch's setting does not
// reach it) and glibc malloc trim/mmap thresholds (returning memory to the system after every
// batch was seen to double a batched forward pass).
RuntimeReport ConfigureRuntime(int threads);

}  // namespace sage
