#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, into build-sanitize/, the sanitizer build of
# scripts/configure-sanitizers.sh) and runs each for SECONDS
# (default 300) on its seed corpus (fuzz/corpus/<target>/) and kept crash inputs
# (tests/data/fuzz_regressions/<target>/). New corpus entries go to build-sanitize/fuzz/corpus/<target>/,
# crash inputs to build-sanitize/fuzz/artifacts/<target>/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 600 obj gltf
#   scripts/fuzz.sh build                     only configure and build (the CI stage 40-fuzz.sh)
# Targets: marker_csv trc weights_csv case_json obj gltf preset preset_structure. Exit 1 if any target crashed,
# after printing each crash input's path and base64 (keep it in tests/data/fuzz_regressions/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_FUZZ_BUILD_DIR:-$root/build-sanitize}"
seconds="${1:-300}"
shift || true
if [ "$seconds" = print-crashes ]; then
  # scripts/fuzz.sh print-crashes TARGET...: the crash inputs of the last run, path and base64.
  for target in "$@"; do
    for crash in "$build/fuzz/artifacts/$target"/*; do
      [ -f "$crash" ] || continue
      echo "fuzz_$target crash input: $crash (keep it in tests/data/fuzz_regressions/$target/); base64:"
      base64 -w 0 "$crash" | head -c 8192
      echo
    done
  done
  exit 0
fi
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(marker_csv trc weights_csv case_json obj gltf preset preset_structure)

"$root/scripts/configure-sanitizers.sh" "$build"
cmake --build "$build" --target "${targets[@]/#/fuzz_}" --parallel "$(nproc)"
[ "$seconds" = build ] && exit 0

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
export ASAN_SYMBOLIZER_PATH="${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || true)}"
failed=()
for target in "${targets[@]}"; do
  corpus="$build/fuzz/corpus/$target"
  artifacts="$build/fuzz/artifacts/$target/"
  rm -rf "$artifacts" && mkdir -p "$corpus" "$artifacts"
  inputs=("$corpus" "$root/fuzz/corpus/$target")
  [ -d "$root/tests/data/fuzz_regressions/$target" ] &&
    inputs+=("$root/tests/data/fuzz_regressions/$target")
  echo "== fuzz_$target for ${seconds} s"
  if ! "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts" "${inputs[@]}"; then
    failed+=("$target")
  fi
done
for target in "${failed[@]}"; do
  "$root/scripts/fuzz.sh" print-crashes "$target"
done
[ ${#failed[@]} -eq 0 ] || { echo "fuzz: crashes in ${failed[*]}"; exit 1; }
echo "fuzz: no crash in ${targets[*]}"
