# fuzz/: libFuzzer targets for every reader of user files (-DFACEGRAPH_BUILD_FUZZ=ON, clang).
# scripts/configure-sanitizers.sh configures build-sanitize with clang++-14, FACEGRAPH_SANITIZE="address;undefined"
# and -fsanitize=fuzzer-no-link on everything, so the libraries are instrumented for coverage;
# the targets themselves link the libFuzzer driver (-fsanitize=fuzzer).
# Each target is a CTest test labelled `fuzz` that runs for FACEGRAPH_FUZZ_SECONDS on the seed
# corpus fuzz/corpus/<target>/ plus the kept crash inputs tests/data/fuzz_regressions/<target>/,
# writing new corpus entries to <build>/fuzz/corpus/<target>/ and crash inputs to
# <build>/fuzz/artifacts/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14, or use scripts/fuzz.sh")
endif()
set(FACEGRAPH_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs as a CTest test")
# A fixed seed makes the CI runs repeatable (a finding there reproduces with the same command);
# scripts/fuzz.sh's longer runs use random seeds. 0: random.
set(FACEGRAPH_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the CTest runs (0: random)")
# The top level enables testing only after adding this folder.
enable_testing()

add_custom_target(fuzz_targets)
# facegraph_add_fuzz_target(NAME LIBS lib...): fuzz/<NAME>_fuzz.cpp -> fuzz_<NAME>.
function(facegraph_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  set(_target fuzz_${name})
  add_executable(${_target} "${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp")
  target_link_libraries(${_target} PRIVATE ${ARG_LIBS} facegraph_warnings)
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${_target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets ${_target})

  set(_corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}")
  set(_artifacts "${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}/")
  file(MAKE_DIRECTORY "${_corpus}" "${_artifacts}")
  set(_seeds "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set(_regressions "${PROJECT_SOURCE_DIR}/tests/data/fuzz_regressions/${name}")
  set(_inputs "${_corpus}" "${_seeds}")
  if(EXISTS "${_regressions}")
    list(APPEND _inputs "${_regressions}")
  endif()
  add_test(NAME ${_target}
           COMMAND ${_target} -max_total_time=${FACEGRAPH_FUZZ_SECONDS} -seed=${FACEGRAPH_FUZZ_SEED} -timeout=20
                   -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${_artifacts}
                   ${_inputs})
  set_tests_properties(${_target} PROPERTIES
    LABELS fuzz
    TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endfunction()

facegraph_add_fuzz_target(marker_csv LIBS facegraph_io)
facegraph_add_fuzz_target(trc LIBS facegraph_io)
facegraph_add_fuzz_target(weights_csv LIBS facegraph_io)
facegraph_add_fuzz_target(case_json LIBS facegraph_io)
facegraph_add_fuzz_target(obj LIBS facegraph_io)
facegraph_add_fuzz_target(gltf LIBS facegraph_io)
facegraph_add_fuzz_target(preset LIBS facegraph_runner)
facegraph_add_fuzz_target(preset_structure LIBS facegraph_runner)

# Not a fuzz target: writes the glTF seeds of corpus/gltf/ (kept in the repository).
add_executable(fuzz_make_gltf_seeds "${CMAKE_CURRENT_SOURCE_DIR}/make_gltf_seeds.cpp")
target_link_libraries(fuzz_make_gltf_seeds PRIVATE facegraph_io facegraph_warnings)
