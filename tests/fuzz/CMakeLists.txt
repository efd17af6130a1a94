# libFuzzer targets (LIESLAM_FUZZ=ON, clang): run them with scripts/fuzz.sh.
foreach(target g2o_fuzz imu_log_fuzz)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE lieslam_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
