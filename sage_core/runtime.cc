#include "sage_core/runtime.h"

#include <malloc.h>
#include <torch/torch.h>

#include <sstream>
#include <thread>

// OpenBLAS exports these; weak so that the program still links and runs with another BLAS.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));
extern "C" int openblas_get_num_threads(void) __attribute__((weak));

namespace sage {

std::string RuntimeReport::summary() const {
  std::ostringstream s;
  s << "torch threads " << torch_threads << ", blas threads " << blas_threads << ", cuda "
    << (cuda_available ? "yes" : "no");
  return s.str();
}

RuntimeReport ConfigureRuntime(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  torch::set_num_threads(threads);
  static bool interop_set = false;  // LibTorch allows setting inter-op threads only once
  if (!interop_set) {
    torch::set_num_interop_threads(1);
    interop_set = true;
  }
  RuntimeReport report;
  report.torch_threads = torch::get_num_threads();
  report.blas_threads = -1;
  if (openblas_set_num_threads != nullptr) {
    openblas_set_num_threads(threads);
    report.blas_threads =
        openblas_get_num_threads != nullptr ? openblas_get_num_threads() : threads;
  }
  report.cuda_available = torch::cuda::is_available();
  return report;
}

}  // namespace sage
