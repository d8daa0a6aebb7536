# Threading tests also run in the ThreadSanitizer build (ctest -L threads); they use the
# std::thread executor there, since Debian's oneTBB is not instrumented.
set(graph_threads_test_LABELS fast threads)
