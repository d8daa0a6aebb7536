// Reading and writing faces: the ICT neutral (9409 vertices, 9230 quads) and its 57-shape rig
// from 58 OBJs, and the same rig as a .glb (these need ../shared/data/ict-face and skip
// otherwise); OBJ sequences of the ICT face and of the procedural sample.
//
//   bench_io                          all timings
//   bench_io --benchmark_filter=Rig   the rig loads only
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>

#include "core/io/animation.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/gltf.hpp"
#include "core/io/obj.hpp"
#include "core/io/rig.hpp"
#include "core/io/text.hpp"
#include "samples/sample_case.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kIct = fs::path(FACEGRAPH_DATA_DIR) / "ict-face";

bool have_ict(benchmark::State& state) {
  if (fs::exists(kIct / "generic_neutral_mesh.obj")) return true;
  state.SkipWithError("../shared/data/ict-face is absent");
  return false;
}

fs::path scratch(const char* name) {
  const fs::path dir = fs::temp_directory_path() / "facegraph-bench-io";
  fs::create_directories(dir);
  return dir / name;
}

void BM_ReadObjIctNeutral(benchmark::State& state) {
  if (!have_ict(state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(fg::read_obj(kIct / "generic_neutral_mesh.obj"));
  state.SetBytesProcessed(state.iterations() *
                          static_cast<int64_t>(fs::file_size(kIct / "generic_neutral_mesh.obj")));
}
BENCHMARK(BM_ReadObjIctNeutral)->Unit(benchmark::kMillisecond);

void BM_WriteObjIctNeutral(benchmark::State& state) {
  if (!have_ict(state)) return;
  const fg::Mesh mesh = fg::read_obj(kIct / "generic_neutral_mesh.obj");
  for (auto _ : state) fg::write_obj(scratch("neutral.obj"), mesh);
}
BENCHMARK(BM_WriteObjIctNeutral)->Unit(benchmark::kMillisecond);

// The whole rig: 58 files, parsed in parallel on `threads` TBB threads.
void BM_ReadIctRigFromObjs(benchmark::State& state) {
  if (!have_ict(state)) return;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<size_t>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        fg::read_rig_obj_folder(kIct / "generic_neutral_mesh.obj", kIct / "expressions"));
}
BENCHMARK(BM_ReadIctRigFromObjs)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WriteIctRigGlb(benchmark::State& state) {
  if (!have_ict(state)) return;
  const fg::Rig rig =
      fg::read_rig_obj_folder(kIct / "generic_neutral_mesh.obj", kIct / "expressions");
  for (auto _ : state) fg::write_gltf(scratch("rig.glb"), rig);
}
BENCHMARK(BM_WriteIctRigGlb)->Unit(benchmark::kMillisecond);

void BM_ReadIctRigGlb(benchmark::State& state) {
  if (!have_ict(state)) return;
  fg::write_gltf(scratch("rig.glb"),
                 fg::read_rig_obj_folder(kIct / "generic_neutral_mesh.obj", kIct / "expressions"));
  for (auto _ : state) benchmark::DoNotOptimize(fg::read_gltf_rig(scratch("rig.glb")));
}
BENCHMARK(BM_ReadIctRigGlb)->Unit(benchmark::kMillisecond);

// Reads the OBJ sequence in `folder` as a shot is read, on state.range(0) TBB threads; bytes per
// second counts the files' bytes.
void time_sequence(benchmark::State& state, const fs::path& folder) {
  std::int64_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(folder))
    bytes += static_cast<std::int64_t>(entry.file_size());
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(fg::read_obj_sequence(folder));
  state.SetBytesProcessed(state.iterations() * bytes);
}

// 120 frames of the ICT face, each the neutral plus one of its expressions (about 55 MB; the
// ICT's numbers have about 6 digits), written once; empty without the ICT data.
fs::path ict_sequence() {
  static const fs::path folder = [] {
    const fs::path dir = scratch("sequence");
    if (!fs::exists(kIct / "generic_neutral_mesh.obj")) return fs::path();
    const fg::Rig rig =
        fg::read_rig_obj_folder(kIct / "generic_neutral_mesh.obj", kIct / "expressions");
    fg::Animation shot;
    shot.kind = fg::Animation::Kind::FullMesh;
    for (int f = 0; f < 120; ++f) {
      shot.frame_numbers.push_back(f + 1);
      shot.frames.push_back(rig.shape_positions(f % rig.num_shapes()));
    }
    fs::remove_all(dir);
    fg::write_obj_sequence(dir, rig.neutral, shot);
    return dir;
  }();
  return folder;
}

// The procedural sample's source frames as `facegraph sample` writes them (9132 vertices, 120
// of the frames of `--frames 1000`'s animation, about 84 MB): computed coordinates written
// shortest round-trip, 16–17 significant digits, the text `facegraph retarget` reads.
fs::path sample_sequence() {
  static const fs::path folder = [] {
    const fs::path dir = scratch("sample-sequence");
    fg::samples::SampleOptions options;
    options.frames = 120;
    const fg::samples::SampleCase sample = fg::samples::make_sample_case(options);
    fs::remove_all(dir);
    fg::write_obj_sequence(dir, sample.grid.topology, sample.source);
    return dir;
  }();
  return folder;
}

// An OBJ sequence as a shot is read (issue 18's goal: ≥ 600 MB/s on 2 cores, page cache warm).
void BM_ReadIctObjSequence(benchmark::State& state) {
  if (!have_ict(state)) return;
  time_sequence(state, ict_sequence());
}
BENCHMARK(BM_ReadIctObjSequence)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadSampleObjSequence(benchmark::State& state) {
  time_sequence(state, sample_sequence());
}
BENCHMARK(BM_ReadSampleObjSequence)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The coordinates of the first frame of the ICT sequence (0) or the sample's (1), parsed from
// memory one after another as the OBJ reader does (parse_double_prefix), without the file, the
// faces or the line scan: bytes per second counts the numbers' text.
void BM_ParseObjNumbers(benchmark::State& state) {
  if (state.range(0) == 0 && !have_ict(state)) return;
  const fs::path folder = state.range(0) == 0 ? ict_sequence() : sample_sequence();
  const std::string text = fg::read_file(fg::sequence_file_name((folder / "frame_").string(), 1));
  std::vector<std::pair<const char*, const char*>> numbers;  // each number to the text's end
  std::int64_t bytes = 0;
  for (std::string_view line : fg::split_lines(text)) {
    if (!line.starts_with("v ")) continue;
    for (std::string_view field : fg::split_fields(line.substr(2), ' ')) {
      numbers.emplace_back(field.data(), text.data() + text.size());  // as the reader calls it
      bytes += static_cast<std::int64_t>(field.size());
    }
  }
  for (auto _ : state)
    for (const auto& [first, last] : numbers) {
      double value = 0;
      benchmark::DoNotOptimize(fg::parse_double_prefix(first, last, value));
      benchmark::DoNotOptimize(value);
    }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["per_number"] = benchmark::Counter(
      static_cast<double>(numbers.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ParseObjNumbers)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
