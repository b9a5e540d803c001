#include "expectation_maximization_learner.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::ExpectationMaximizationLearner)
