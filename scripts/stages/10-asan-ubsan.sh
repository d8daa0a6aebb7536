#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of core/graph/nodes/cli/samples and their
# tests, plus tests/reliability (not the Python module, not the editor), in the sanitizer build
# of scripts/configure-sanitizers.sh (clang, shared with the fuzz stage). UBSan halts on the
# first finding (-fno-sanitize-recover=all, set by FACEGRAPH_SANITIZE), ASan on the first error
# and on leaks. The real-data tests (label `data`) stay in the Release stage: under ASan they
# take minutes and run no code the sample does not.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
asan="${FACEGRAPH_BUILD_DIR:-$root/build}-sanitize"
jobs="$(nproc)"
"$root/scripts/configure-sanitizers.sh" "$asan"
# tests_core also builds the nested tests/core/io/ (tests_core_io).
folders=(core graph nodes samples cli)
[ -f "$root/tests/reliability/CMakeLists.txt" ] && folders+=(reliability)
cmake --build "$asan" --target facegraph "${folders[@]/#/tests_}" --parallel "$jobs"

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
export ASAN_SYMBOLIZER_PATH="${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || true)}"
# The reliability tests' repeats are lowered here; the Release stage runs them in full. ASan makes
# a round several times slower, and these tests were the stage's tail (8 cancellation rounds 80 s,
# 30 kills 71 s): 5 random cancellations of the Release run's 100 (a round of the supplemental
# preset takes about 10 s under ASan), 10 SIGKILLs of its 30.
export FACEGRAPH_CANCEL_ROUNDS="${FACEGRAPH_CANCEL_ROUNDS:-5}"
export FACEGRAPH_CRASH_KILLS="${FACEGRAPH_CRASH_KILLS:-10}"
# Only the tests of the folders built above (other folders' test programs are not built here and
# would show up as *_NOT_BUILT). Run in the Release stage only: the tests that compare whole
# runs with each other (the graph against retarget() for every strategy, dense; one thread against
# many), 200 s of this stage's test time: each runs code the other tests here run under the
# sanitizers, and what they add is equality, which a sanitizer does not check.
equal_runs='NodesPipeline\.(EveryStrategy|DenseGraph)ReproducesCoreRetarget|RunCommand\.ResultsDoNotDependOnThreads'
ctest --test-dir "$asan" --output-on-failure --parallel "$jobs" -LE 'data|fuzz' \
  -E "_NOT_BUILT\$|$equal_runs"
