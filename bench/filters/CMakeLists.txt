# filter.ukf / filter.ukf + smoother.urts / filter.ekf + smoother.rts per-epoch timings
# (plugin classes compiled in; portable flags: nothing beyond the build type's defaults).
add_executable(bench_filters bench_filters.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ukf/unscented_kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ukf/covariance_repair.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ekf/extended_kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/smoother/urts/unscented_rts_smoother.cpp
  ${PROJECT_SOURCE_DIR}/plugins/smoother/rts/rts_smoother.cpp
  ${PROJECT_SOURCE_DIR}/plugins/model/range_bearing/range_bearing_model.cpp)
target_link_libraries(bench_filters PRIVATE estgraph_estimation benchmark::benchmark)
