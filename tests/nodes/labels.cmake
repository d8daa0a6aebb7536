# The pipeline and CLI tests write and run the procedural sample (40 frames, a few seconds each).
set(nodes_pipeline_test_LABELS slow)
set(nodes_run_command_test_LABELS slow)
