// libFuzzer target fuzz_preset_structure: see read_structured_preset_input in fuzz_readers.hpp.
#include "fuzz/fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fg::fuzz::read_structured_preset_input(data, size);
  return 0;
}
