#include "tasks/highway/planner.h"

#include "engine/linear_solve.h"
#include "engine/visitation.h"

namespace apprentice::tasks::highway {

Result<Eigen::VectorXd> HighwayPlanner::Evaluate(const engine::Policy& policy) {
  if (policy.num_states() != mdp_.num_states() || policy.num_actions() != mdp_.num_actions())
    return Error{"the policy does not fit the highway MDP"};
  Result<Eigen::VectorXd> d = engine::SolveSparse(engine::PolicySystem(mdp_, policy), mdp_.initial, Eigen::VectorXd(),
                                                    1e-13, /*transpose=*/true);
  if (!d) return d.error();
  return Eigen::VectorXd(engine::FeatureExpectationsFromVisitation(mdp_, *d, policy) * (1.0 - mdp_.gamma));
}

}  // namespace apprentice::tasks::highway
