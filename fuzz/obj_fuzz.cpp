// libFuzzer target fuzz_obj: see read_obj_input in fuzz_readers.hpp.
#include "fuzz/fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fg::fuzz::read_obj_input(data, size);
  return 0;
}
