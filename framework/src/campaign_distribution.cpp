#include "estgraph/framework/campaign_distribution.hpp"

namespace estgraph::framework {

CampaignDistribution::~CampaignDistribution() = default;

}  // namespace estgraph::framework
