// k-nearest-neighbour policy: the training observations, standardised (z = (o − mean) / scale,
// population standard deviation), in a nanoflann k-d tree (Blanco & Rai 2014, nanoflann; exact
// Euclidean search). Discrete actions: Output = the fraction of the k neighbours voting for each
// action (Act takes the majority; ties go to the lowest index). Continuous: the mean of the k
// neighbours' actions. k is capped at the number of training samples. nanoflann stays in this file.
#include <algorithm>
#include <chrono>
#include <nanoflann.hpp>

#include "engine/assert.h"
#include "engine/imitation/policy_parts.h"

namespace apprentice::imitation::detail {
namespace {

using engine::Json;
using engine::JsonCursor;

// The standardised points, row-major (nanoflann's dataset adaptor interface).
struct PointCloud {
  std::vector<double> coordinates;
  size_t dimensions = 0;
  size_t kdtree_get_point_count() const { return dimensions == 0 ? 0 : coordinates.size() / dimensions; }
  double kdtree_get_pt(size_t index, size_t dim) const { return coordinates[index * dimensions + dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, -1, size_t>;

// Points and tree together behind one pointer: the tree keeps a reference to the cloud, so they
// must not move apart.
struct Index {
  PointCloud cloud;
  Eigen::MatrixXd labels;  ///< one ActionVector row per point
  std::unique_ptr<Tree> tree;
  void Build() {
    tree = std::make_unique<Tree>(cloud.dimensions, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }
};

class KnnPolicy final : public Policy {
 public:
  KnnPolicy(ActionSpace space, int observation_size, int k)
      : Policy(std::move(space)), observation_size_(observation_size), k_(k) {}

  std::string Kind() const override { return "knn"; }
  bool Fitted() const override { return index_ != nullptr; }
  std::unique_ptr<Policy> Fresh() const override { return std::make_unique<KnnPolicy>(actions_, observation_size_, k_); }

  Result<FitReport> Fit(const Dataset& data, const FitOptions& options) override {
    const auto start = std::chrono::steady_clock::now();
    if (Status s = CheckFitData(Kind(), data, actions_, observation_size_); !s) return s.error();
    if (options.stop.stop_requested()) return Stopped(Kind());
    const Split split = SplitSamples(data.size(), options.validation_fraction, options.seed);
    const Eigen::MatrixXd raw = ObservationRows(data, split.train);
    standardizer_ = Standardizer::Fit(raw);
    SetPoints(standardizer_.ApplyRows(raw), LabelRows(data, split.train));
    FitReport report;
    report.epochs = 1;
    report.samples = static_cast<int>(split.train.size());
    report.training_loss = MeanSquaredError(*this, data, split.train);
    report.validation_loss = MeanSquaredError(*this, data, split.validation);
    if (options.progress) options.progress(1.0, report.training_loss);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

  Eigen::VectorXd Output(const Eigen::VectorXd& observation) const override {
    APPRENTICE_ASSERT(observation.size() == observation_size_);
    if (!index_) return UntrainedOutput(actions_);
    const Eigen::VectorXd z = standardizer_.Apply(observation);
    const size_t k = std::min<size_t>(static_cast<size_t>(k_), index_->cloud.kdtree_get_point_count());
    std::vector<size_t> neighbours(k);
    std::vector<double> distances(k);
    const size_t found = index_->tree->knnSearch(z.data(), k, neighbours.data(), distances.data());
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(index_->labels.cols());
    for (size_t i = 0; i < found; ++i) sum += index_->labels.row(static_cast<Eigen::Index>(neighbours[i])).transpose();
    return sum / static_cast<double>(std::max<size_t>(found, 1));
  }

  Json Save() const override {
    Json j = PolicyHeader(Kind(), actions_, observation_size_);
    j["k"] = k_;
    j["trained"] = Fitted();
    if (!Fitted()) return j;
    j["standardize"] = standardizer_.Save();
    // the standardised points are stored as they were indexed, so a reload searches the same tree
    const size_t n = index_->cloud.kdtree_get_point_count();
    Json points = Json::array();
    for (size_t i = 0; i < n; ++i)
      points.push_back(Json(std::vector<double>(index_->cloud.coordinates.begin() + static_cast<std::ptrdiff_t>(i * index_->cloud.dimensions),
                                                index_->cloud.coordinates.begin() + static_cast<std::ptrdiff_t>((i + 1) * index_->cloud.dimensions))));
    j["points"] = std::move(points);
    j["labels"] = MatrixJson(index_->labels);
    return j;
  }

  void Load(const JsonCursor& json) {
    if (!json["trained"].Bool()) return;
    standardizer_ = Standardizer::Load(json["standardize"], observation_size_);
    const JsonCursor points = json["points"];
    const size_t n = points.ArraySize();
    if (n == 0 || n > static_cast<size_t>(kMaxStoredSamples))
      points.Fail("between 1 and " + std::to_string(kMaxStoredSamples) + " points");
    const int width = actions_.Discrete() ? actions_.discrete : actions_.Dimensions();
    SetPoints(LoadMatrix(points, static_cast<int>(n), observation_size_),
              LoadMatrix(json["labels"], static_cast<int>(n), width));
  }

 private:
  void SetPoints(const Eigen::MatrixXd& z, Eigen::MatrixXd labels) {
    auto index = std::make_unique<Index>();
    index->cloud.dimensions = static_cast<size_t>(z.cols());
    index->cloud.coordinates.resize(static_cast<size_t>(z.size()));
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        index->cloud.coordinates.data(), z.rows(), z.cols()) = z;
    index->labels = std::move(labels);
    index->Build();
    index_ = std::move(index);
  }

  int observation_size_;
  int k_;
  Standardizer standardizer_;
  std::unique_ptr<Index> index_;
};

}  // namespace

std::unique_ptr<Policy> MakeKnn(const ActionSpace& space, int observation_size, int k) {
  return std::make_unique<KnnPolicy>(space, observation_size, k);
}

std::unique_ptr<Policy> LoadKnn(const JsonCursor& json, const ActionSpace& space, int observation_size) {
  const int k = static_cast<int>(json["k"].Int(1, kMaxK));
  auto policy = std::make_unique<KnnPolicy>(space, observation_size, k);
  policy->Load(json);
  return policy;
}

}  // namespace apprentice::imitation::detail
