# Learners (issue 9): learner.em (both M-steps, SQUAREM), learner.scoring and
# learner.augmented_state compiled into the tests with the linear-Gaussian model and the exact
# filter / smoother, checked against the closed-form maximum-likelihood estimate.
set(LEARNER_TEST_SOURCES
  ${PROJECT_SOURCE_DIR}/plugins/learner/em/expectation_maximization_learner.cpp
  ${PROJECT_SOURCE_DIR}/plugins/learner/em/parameter_m_step.cpp
  ${PROJECT_SOURCE_DIR}/plugins/learner/scoring/fisher_scoring_learner.cpp
  ${PROJECT_SOURCE_DIR}/plugins/learner/augmented_state/augmented_state_learner.cpp
  ${PROJECT_SOURCE_DIR}/plugins/learner/augmented_state/augmented_state_model.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ukf/unscented_kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ukf/covariance_repair.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ekf/extended_kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/smoother/urts/unscented_rts_smoother.cpp
  ${PROJECT_SOURCE_DIR}/plugins/model/nonstationary_growth/nonstationary_growth_model.cpp)
add_executable(test_learners_linear test_learners_linear.cpp ${LEARNER_TEST_SOURCES})
target_link_libraries(test_learners_linear PRIVATE linear_gaussian_test_support GTest::gtest_main)
target_include_directories(test_learners_linear PRIVATE ${PROJECT_SOURCE_DIR}/tests/linear_gaussian)
gtest_discover_tests(test_learners_linear)

# Through the host: the learner configs and their bad inputs.
add_executable(test_learners_host test_learners_host.cpp)
target_link_libraries(test_learners_host PRIVATE estgraph_framework GTest::gtest_main)
target_compile_definitions(test_learners_host PRIVATE
  ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
  ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
add_dependencies(test_learners_host learner_em learner_scoring learner_augmented_state sink_calibration_table
  sink_summary_metrics model_linear_gaussian model_nonstationary_growth source_model_simulation filter_kalman
  smoother_rts filter_ukf smoother_urts)
gtest_discover_tests(test_learners_host PROPERTIES TIMEOUT 300)

# takeoff-510 through the host (configs/paper): a few runs in the default suite, the 50-run
# table labelled long.
add_executable(test_learners_tight test_learners_tight.cpp)
target_link_libraries(test_learners_tight PRIVATE estgraph_framework GTest::gtest_main)
target_compile_definitions(test_learners_tight PRIVATE
  ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
  ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
add_dependencies(test_learners_tight learner_em learner_scoring learner_augmented_state sink_calibration_table
  source_ins_gnss_simulator model_tight_ins_gps filter_ukf smoother_urts filter_ekf smoother_rts)
gtest_discover_tests(test_learners_tight TEST_FILTER "TightLearners.*" PROPERTIES TIMEOUT 600)
gtest_discover_tests(test_learners_tight TEST_FILTER "TightLearnersLong.*" PROPERTIES LABELS long TIMEOUT 3600)
