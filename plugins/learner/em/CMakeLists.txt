estgraph_add_plugin(learner_em
  SOURCES expectation_maximization_learner.cpp parameter_m_step.cpp plugin_entry.cpp
  LINK estgraph_estimation)
