// libFuzzer target fuzz_preset: see read_preset_input in fuzz_readers.hpp.
#include "fuzz/fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fg::fuzz::read_preset_input(data, size);
  return 0;
}
