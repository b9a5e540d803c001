#include "augmented_state_learner.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::AugmentedStateLearner)
