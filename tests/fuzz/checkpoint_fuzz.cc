// Checkpoint files (header and blobs): the reader checks every number before it allocates.
#include <unistd.h>

#include <fstream>

#include "fuzz_contract.h"
#include "sage_core/model/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/sage_checkpoint_fuzz." + std::to_string(::getpid());
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  sage::fuzz::ExpectAcceptedOrRefused([&] { sage::LoadCheckpoint(path); });
  return 0;
}
