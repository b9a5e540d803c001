# Learners on takeoff-510 (issue 9): one E-step, one relinearisation, one Cramér–Rao evaluation,
# and the fast learners to convergence in E-steps' worth of time. The model and the learners
# are compiled in; source, filter and smoother plugins come from the build tree.
set(TIGHT_DIR ${PROJECT_SOURCE_DIR}/tests/tight_ins_gps)
add_executable(bench_learners bench_learners.cpp
  ${TIGHT_DIR}/takeoff_scenario.cpp
  ${PROJECT_SOURCE_DIR}/plugins/model/tight_ins_gps/tight_ins_gps_model.cpp
  ${PROJECT_SOURCE_DIR}/plugins/learner/em/expectation_maximization_learner.cpp
  ${PROJECT_SOURCE_DIR}/plugins/learner/em/parameter_m_step.cpp
  ${PROJECT_SOURCE_DIR}/plugins/learner/scoring/fisher_scoring_learner.cpp)
target_include_directories(bench_learners PRIVATE ${TIGHT_DIR} ${PROJECT_SOURCE_DIR}/plugins/model/tight_ins_gps
  ${PROJECT_SOURCE_DIR}/plugins/learner/em ${PROJECT_SOURCE_DIR}/plugins/learner/scoring)
target_link_libraries(bench_learners PRIVATE estgraph_navigation estgraph_estimation estgraph_framework benchmark::benchmark)
target_compile_definitions(bench_learners PRIVATE
  ESTGRAPH_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs"
  ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
add_dependencies(bench_learners source_ins_gnss_simulator filter_ukf smoother_urts)
