// libFuzzer target fuzz_case_json: see read_case_json_input in fuzz_readers.hpp.
#include "fuzz/fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fg::fuzz::read_case_json_input(data, size);
  return 0;
}
