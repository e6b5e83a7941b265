#pragma once
// What imitation learners learn from: observations and the action taken there, with who acted
// and why (docs/imitation.md). Behavioural cloning's demonstrations, DAgger's expert-labelled
// roll-outs and HG-DAgger's / ThriftyDAgger's intervention segments are all a Dataset; the
// workbench saves and loads it (versioned JSON, or a binary body behind a JSON header for large
// ones) and draws it over the world (the distribution-shift picture).
//
// Thread contract: a value; a learner thread owns the one it grows and publishes copies.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/imitation/environment.h"
#include "engine/result.h"

namespace apprentice::imitation {

/// Who was in control when a sample was taken.
enum class Actor { kRobot, kExpert, kPerson };

/// Why that actor was in control (or why the robot asked for help).
enum class Reason {
  kNone,           ///< the robot drove by itself
  kDemonstration,  ///< part of a demonstration (the expert or a person driving throughout)
  kMixture,        ///< DAgger's β_i mixture chose the expert for this step
  kPersonTookOver, ///< a person pressed the takeover key (HG-DAgger)
  kNovel,          ///< ThriftyDAgger / EnsembleDAgger: ensemble doubt above its threshold
  kRisky,          ///< ThriftyDAgger: Q_risk says the goal is unlikely from here
  kDiscrepancy,    ///< EnsembleDAgger: the novice's action is too far from the expert's
  kUnsafe,         ///< SafeDAgger: the safety classifier predicts a large deviation
};

/// A short lowercase word for each ("robot", "novel", …), as written in files and gauges.
const char* ActorName(Actor actor);
const char* ReasonName(Reason reason);
Result<Actor> ParseActor(const std::string& text);
Result<Reason> ParseReason(const std::string& text);

/// One labelled observation. `action` is the label the learner trains on (the expert's or the
/// person's action), `acted` what was actually applied (the robot's, in a DAgger roll-out).
struct Sample {
  Eigen::VectorXd observation;
  Action action;
  Action acted;
  Actor actor = Actor::kExpert;
  Reason reason = Reason::kDemonstration;
  int episode = 0;
  int step = 0;
  /// Where in the world the robot was (for the distribution-shift picture), world coordinates.
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

struct Dataset {
  ActionSpace actions;
  std::vector<std::string> observation_names;
  std::vector<Sample> samples;

  bool empty() const { return samples.empty(); }
  int size() const { return static_cast<int>(samples.size()); }
  /// Observations as rows (size × observation_names.size()).
  Eigen::MatrixXd Observations() const;
  /// Appends `other`'s samples; fails when the spaces or observation names differ.
  Status Append(const Dataset& other);
};

/// An action as a vector the policies regress on and the gates measure distances between: the
/// value for a continuous space, the one-hot vector of length `discrete` for a discrete one.
Eigen::VectorXd ActionVector(const Action& action, const ActionSpace& space);
/// ‖a − b‖² in ActionVector terms (discrete actions: 0 when equal, 2 when not).
double ActionDistanceSquared(const Action& a, const Action& b, const ActionSpace& space);

/// Versioned JSON ("apprentice-dataset", version 1) or, for `.bin` paths, a JSON header line and
/// little-endian doubles. Writes are atomic; loads name the file and the place on failure.
Status SaveDataset(const Dataset& data, const std::string& path);
Result<Dataset> LoadDataset(const std::string& path);

}  // namespace apprentice::imitation
