# Labels of tests/cli (default: fast). The batch tests run real `facegraph` processes; the Slurm
# one starts a single-node cluster (munged, slurmctld, slurmd) for the duration of the test.
set(cli_batch_manifest_test_LABELS fast farm)
set(cli_batch_local_test_LABELS slow farm)
set(cli_batch_slurm_test_LABELS slow farm)
set(cli_batch_script_test_LABELS slow farm)
