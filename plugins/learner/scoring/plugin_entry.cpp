#include "fisher_scoring_learner.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::FisherScoringLearner)
