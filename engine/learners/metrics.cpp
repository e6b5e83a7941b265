#include "engine/learners/metrics.h"

namespace apprentice::learners {

// Placeholder until the metrics land.
Result<LearnedMetrics> ComputeMetrics(const engine::TabularMdp&, const Eigen::VectorXd&,
                                      const LearnedResult&, const Eigen::VectorXd&, bool) {
  return Error{"learned-behaviour metrics are not implemented yet"};
}

}  // namespace apprentice::learners
