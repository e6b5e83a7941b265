#pragma once
// The conformance suite's checks (tests/tasks/conformance_test.cpp runs them over every registered
// task): each takes a task's registry entry, builds fresh tasks with its factory, and answers a
// testing::AssertionResult whose message names the preset, the edit, the file or the learner that
// failed. They know no task: what they drive is the Task interface alone (tasks/task.h), so a
// task registered with a factory is checked without a line here. A test-only broken task shows
// each of them can fail.

#include <gtest/gtest.h>

#include <string>

#include "tasks/registry.h"

namespace apprentice::tasks::conformance {

/// A fresh folder under /tmp (mkdtemp), removed with everything in it when this goes.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// The whole file ("" when it cannot be read).
std::string ReadBytes(const std::string& path);

/// Every preset opens clean (not Dirty, a name, finite non-degenerate Bounds); an unknown preset
/// fails with a message and keeps the document.
::testing::AssertionResult CheckPresets(const TaskInfo& info);
/// For every preset: save → open → save gives the same bytes, for the world and (where the
/// preset's demonstrations save) for the demonstrations; a save leaves the task clean. At least
/// one preset must have demonstrations that save; where none opens with any, presets after one of
/// the task's edits (EditKinds) are tried until one has.
::testing::AssertionResult CheckRoundTrip(const TaskInfo& info, const TempDir& dir);
/// For every EditKinds() entry, on the first preset it applies to (else the first preset after one
/// other edit, e.g. deleting a demonstration after choosing a style's): the edit makes the document
/// dirty with a new version and a labelled undo step; Undo restores the saved bytes and the
/// clean state; Redo then Undo round-trips. A task listing no edit kinds fails.
::testing::AssertionResult CheckUndo(const TaskInfo& info, const TempDir& dir);
/// For every preset: Draw is non-empty and every coordinate finite; Caption and every Legend
/// label non-empty.
::testing::AssertionResult CheckDraw(const TaskInfo& info);
/// Every learner of Learners() runs 2 iterations (fewer only when it finished) on the first
/// preset the default learner builds a run on (else the first preset after one edit), with finite
/// weights, μ and objective in every record.
::testing::AssertionResult CheckLearners(const TaskInfo& info);
/// Where MakeEnvironment is offered: seeded rollouts repeat (twice on one environment, on a
/// second one, for another seed), Clone continues identically, observations are finite; the
/// Expert's actions on the first 20 states and HumanControl's answer to no keys are valid.
/// `offered` says which of the three the task offers ("environment, expert", or "none").
::testing::AssertionResult CheckEnvironment(const TaskInfo& info, std::string* offered);
/// Corrupt files (truncated, byte soup, 1e999, 10,000-deep nesting, empty, a directory, missing)
/// given to Open and OpenDemonstrations fail without throwing, with a message naming the file,
/// and keep the document (version, paths, dirty, its saved bytes).
::testing::AssertionResult CheckCorruptFiles(const TaskInfo& info, const TempDir& dir);

}  // namespace apprentice::tasks::conformance
