# libFuzzer targets (LIESLAM_FUZZ=ON, clang): run them with scripts/fuzz.sh.
# Each target compiles only its reader's sources (not all of lieslam_core),
# so that a fresh build-fuzz takes a minute; a reader that comes to call
# another file of src/ adds it here (the link error names the symbol).
set(reader_sources_g2o_fuzz ${PROJECT_SOURCE_DIR}/src/io/g2o.cc
  ${PROJECT_SOURCE_DIR}/src/io/g2o_writer.cc)
set(reader_sources_imu_log_fuzz ${PROJECT_SOURCE_DIR}/src/imu/imu_log.cc
  ${PROJECT_SOURCE_DIR}/src/gyro_velocity/gyro_velocity_log.cc
  ${PROJECT_SOURCE_DIR}/src/io/log_records.cc
  ${PROJECT_SOURCE_DIR}/src/io/atomic_file.cc)
# filter_log.cc holds the filter pass of `lieslam filter` beside the reader,
# so its filters and the chi-squared quantile come along for the link.
set(reader_sources_filter_log_fuzz ${PROJECT_SOURCE_DIR}/src/filter/filter_log.cc
  ${PROJECT_SOURCE_DIR}/src/filter/se3_filter.cc
  ${PROJECT_SOURCE_DIR}/src/filter/se3_bias_filter.cc
  ${PROJECT_SOURCE_DIR}/src/solver/chi_squared.cc
  ${PROJECT_SOURCE_DIR}/src/io/log_records.cc
  ${PROJECT_SOURCE_DIR}/src/io/atomic_file.cc)
set(reader_sources_known_inliers_fuzz ${PROJECT_SOURCE_DIR}/src/pgo/gnc.cc)
set(reader_sources_trials_csv_fuzz ${PROJECT_SOURCE_DIR}/studies/monte_carlo_rows.cc
  ${PROJECT_SOURCE_DIR}/factors/jacobian_mode.cc)
set(reader_sources_recorded_fuzz ${PROJECT_SOURCE_DIR}/src/imu/asl_folder.cc
  ${PROJECT_SOURCE_DIR}/src/imu/fix_file.cc
  ${PROJECT_SOURCE_DIR}/src/io/csv.cc
  ${PROJECT_SOURCE_DIR}/src/io/atomic_file.cc)
foreach(target g2o_fuzz imu_log_fuzz filter_log_fuzz known_inliers_fuzz
    trials_csv_fuzz recorded_fuzz)
  add_executable(${target} ${target}.cc ${reader_sources_${target}})
  target_link_libraries(${target} PRIVATE lieslam_lie glog::glog)
  # The readers include their private helpers as "src/..." (the Monte Carlo
  # rows theirs as "studies/...").
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/tests)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
