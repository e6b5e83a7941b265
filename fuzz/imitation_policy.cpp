// A saved policy (apprentice-policy: tabular, linear-softmax, knn, mlp, ensemble) through
// imitation::LoadPolicyFile, then one query of what loaded: a loaded policy must answer an
// observation of its size without crashing (a kNN's tree and an MLP's layers are rebuilt from the
// file). Loading an MLP needs no libtorch (only training does), so the harness links none.
#include <Eigen/Core>

#include "engine/imitation/policy.h"
#include "fuzz_input.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".json");
  auto policy = imitation::LoadPolicyFile(path);
  if (!policy) {
    fuzz::CheckMessage(policy.error());
    return 0;
  }
  // the size the loader accepted, as the policy writes it back
  const int d = (*policy)->Save().at("observation_size").get<int>();
  if (d > 0 && d <= 4096) (void)(*policy)->Output(Eigen::VectorXd::Constant(d, 0.5));
  return 0;
}
