# Labels of the slow or data-heavy test files of tests/core (default: fast).
set(core_retarget_ict_test_LABELS slow data)
set(core_ict_test_LABELS slow data)
set(core_retarget_pairs_test_LABELS slow data)
