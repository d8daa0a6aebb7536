# Threading tests also run in the ThreadSanitizer build (ctest -L threads); they use the
# std::thread executor there, since Debian's oneTBB is not instrumented.
# Only one label: facegraph_add_test passes LABELS through gtest_discover_tests unescaped, so a
# list "fast;threads" arrives as LABELS=fast plus a stray property "threads".
set(graph_threads_test_LABELS threads)
