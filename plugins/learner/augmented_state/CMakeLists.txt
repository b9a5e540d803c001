estgraph_add_plugin(learner_augmented_state
  SOURCES augmented_state_learner.cpp augmented_state_model.cpp plugin_entry.cpp
  LINK estgraph_estimation)
