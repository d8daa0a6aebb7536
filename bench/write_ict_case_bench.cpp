// Writes the ICT-FaceKit retargeting case of tests/support/ict_case.hpp (9409 vertices, 33 of the
// 53 expressions on the target, 180 frames of a real ARKit capture, ground truth) as a case folder
// (core/io/retarget_case.hpp, write_case), for whole-process comparisons such as
// bench/peer_numpy_retarget.py:
//   bench_write_ict_case DIR [--frames N]
// Skips with a message (exit 0, nothing written) when ../shared/data is absent.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/io/retarget_case.hpp"
#include "tests/support/ict_case.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]).starts_with("-")) {
    std::fprintf(stderr, "usage: %s DIR [--frames N]\n", argv[0]);
    return 2;
  }
  int frames = 0;
  for (int i = 2; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--frames") frames = std::atoi(argv[i + 1]);
  if (!fg::testing::ict_data_available()) {
    std::printf("ICT data not found under %s: no case written\n", FACEGRAPH_DATA_DIR);
    return 0;
  }
  try {
    const fg::testing::IctCase ict = fg::testing::make_ict_case(frames);
    fg::write_case(argv[1], ict.c);
    std::printf("wrote %s: %d target vertices, %d shapes, %d frames\n", argv[1],
                ict.c.target.num_vertices(), ict.c.target.num_shapes(), ict.c.source.num_frames());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_write_ict_case: %s\n", e.what());
    return 1;
  }
  return 0;
}
