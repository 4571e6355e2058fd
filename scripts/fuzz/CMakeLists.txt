# The bounded random-mutation fuzzer of the readers (CORRIDOR_FUZZ=ON only;
# run it with scripts/fuzz/run.sh). Not a test: the default suite never
# builds or runs it.
add_executable(corridor_fuzz_readers readers_fuzz.cc)
target_link_libraries(corridor_fuzz_readers PRIVATE corridor_core corridor_montecarlo
  corridor_reports)
corridor_apply_warnings(corridor_fuzz_readers)
