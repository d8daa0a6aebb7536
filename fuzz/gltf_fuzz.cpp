// libFuzzer target fuzz_gltf: see read_gltf_input in fuzz_readers.hpp.
#include "fuzz/fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fg::fuzz::read_gltf_input(data, size);
  return 0;
}
