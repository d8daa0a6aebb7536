// libFuzzer target fuzz_marker_csv: see read_marker_csv_input in fuzz_readers.hpp.
#include "fuzz/fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fg::fuzz::read_marker_csv_input(data, size);
  return 0;
}
