estgraph_add_plugin(learner_scoring
  SOURCES fisher_scoring_learner.cpp plugin_entry.cpp
  LINK estgraph_estimation)
