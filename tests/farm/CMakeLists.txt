# A single-node Slurm cluster on localhost runs a shot as `mien farm submit` sends it (the script
# says what it checks). It skips (77) where slurm-wlm and munge are not installed or cannot start
# (cmake/install-deps.sh --ci installs them); `ctest -L slurm` runs it alone.
add_test(NAME farm.SlurmClusterRendersChunksLikeOneProcess
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:mien> ${PROJECT_SOURCE_DIR}/tests/e2e/data/tiny.script)
# Every wait in the script is bounded (at most about 8 minutes in all); this is the last resort.
# COST: ctest starts the costliest tests first where it has no timings of its own (a fresh
# clone, as in CI); this one, the suite's longest (about 100 s, mostly waiting on Slurm), ran
# last and alone for its whole length in CI's time (docs/BENCHMARKS.md, "CI's time").
set_tests_properties(farm.SlurmClusterRendersChunksLikeOneProcess PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS "farm;slurm" COST 1000)
