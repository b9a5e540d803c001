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
