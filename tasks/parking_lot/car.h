#pragma once
// The parking lot's car, simulated with Box2D 2.4.1: a top-down car (one dynamic box) with
// lateral-friction killing (iforce2d style, capped so it can skid), throttle, brake, reverse and a
// steering limit (yaw rate = v·steer/ρ, |steer| ≤ 1, so the tightest turn has the lot's radius ρ),
// colliding with every obstacle and the boundary; stepped at a fixed rate. Demonstrations record
// pose, gear, speed and controls at a fixed rate with a collision flag; scripted drivers follow a
// reference path (pure pursuit, gear from the path's direction) so demonstrations of the three
// driving styles can be produced without a person. Deterministic: the same lot, controls and rates
// give bit-identical recordings.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/json_io.h"
#include "engine/result.h"
#include "tasks/parking_lot/features.h"
#include "tasks/parking_lot/lot.h"

class b2World;
class b2Body;

namespace apprentice::tasks::parking {

/// What the driver (a person or a script) commands. Thread contract: a value.
struct CarControls {
  double throttle = 0.0;  ///< [0, 1]
  double brake = 0.0;     ///< [0, 1]
  double steer = 0.0;     ///< [−1, 1], positive turns left (counter-clockwise) when driving forward
  bool reverse = false;   ///< the gear: throttle pushes backwards
  bool operator==(const CarControls&) const = default;
};

/// The car's dynamics. Thread contract: a value.
struct CarDynamics {
  double mass = 1500.0;             ///< kg
  double drive_force = 6000.0;      ///< N at full throttle, forward
  double reverse_force = 4000.0;    ///< N at full throttle, reverse
  double brake_force = 12000.0;     ///< N at full brake
  double max_speed = 6.0;           ///< m/s forward
  double max_reverse_speed = 3.0;   ///< m/s
  double max_lateral_impulse = 3000.0;  ///< N·s per step before the tyres skid
  double rolling_drag = 200.0;      ///< N against the motion
};

/// The Box2D world of one lot and its car. Thread contract: not thread safe; one thread.
class CarSim {
 public:
  /// Builds the world: the boundary as a chain loop, boxes and (triangulated) polygons as static
  /// fixtures, the car at the lot's start at rest. `dt` is the fixed physics step (seconds).
  CarSim(const Lot& lot, CarDynamics dynamics = {}, double dt = 1.0 / 60.0);
  ~CarSim();
  CarSim(const CarSim&) = delete;
  CarSim& operator=(const CarSim&) = delete;

  /// One fixed step under `controls` (clamped to their ranges).
  void Step(const CarControls& controls);
  Pose pose() const;
  /// Speed along the heading (negative when rolling backwards), m/s.
  double speed() const;
  /// The car's linear velocity (m/s, world frame) and yaw rate (rad/s).
  Vec2 velocity() const;
  double angular_velocity() const;
  /// True when the car touched an obstacle or the boundary during the last step.
  bool touching() const { return touching_; }
  /// True once the car has touched anything since construction.
  bool ever_collided() const { return ever_collided_; }
  double dt() const { return dt_; }
  double time() const { return time_; }

 private:
  Lot lot_;
  CarDynamics dyn_;
  double dt_;
  double time_ = 0.0;
  std::unique_ptr<b2World> world_;
  b2Body* car_ = nullptr;
  bool touching_ = false;
  bool ever_collided_ = false;
};

/// One recorded sample. Thread contract: a value.
struct DemoSample {
  double t = 0.0;
  Pose pose;
  double speed = 0.0;   ///< along the heading, m/s (negative backwards)
  CarControls controls;
  bool collision = false;  ///< touching an obstacle or the boundary at this sample
};

/// A recorded drive. Thread contract: a value.
struct Demonstration {
  std::string style;  ///< "nice", "sloppy", "reverse", "human", ...
  int goal = 0;       ///< the lot's goal spot it drives to
  double rate = 10.0; ///< samples per second
  std::vector<DemoSample> samples;
  bool reached_goal = false;
  bool Collided() const;
  /// The driven path: samples ≥ 5 cm apart, each flagged reverse when the car moved against its
  /// heading (so a standing car or a gear change without motion adds nothing).
  Path ToPath() const;
};

/// Pure-pursuit tracking of a reference path. Thread contract: a value.
struct DriverOptions {
  double lookahead = 1.0;        ///< m at standstill
  double lookahead_per_speed = 0.4;  ///< s: the look-ahead grows by this times the speed
  double cruise_speed = 2.5;     ///< m/s forward
  double reverse_speed = 1.0;    ///< m/s
  double decel = 1.5;            ///< m/s², the planned braking towards a cusp or the goal
  double goal_tolerance = 0.3;   ///< m: stop when this close to the end at walking speed
  double max_time = 120.0;       ///< s
};

/// One run of constant direction of a reference path, with its cumulative arc length.
struct DriveRun {
  bool reverse = false;
  std::vector<Pose> poses;
  std::vector<double> s;
};
/// The runs of one direction of `reference` (split at every cusp).
std::vector<DriveRun> SplitRuns(const Path& reference);
/// One control step of pure pursuit (Coulter 1992) on run `r`: steer onto the arc through the
/// look-ahead point ahead of index `idx` (the nearest reference point), with the speed planned to
/// stop at the run's end. `u` is the speed in the run's direction, `remaining` the arc length left
/// after `idx`, `rho` the car's minimum turning radius. DriveAlong and the parking expert both
/// drive with it.
CarControls PursueRun(const DriveRun& r, size_t idx, const Pose& pose, double u, double remaining, double rho,
                      const DriverOptions& opt);

/// Drives the car along `reference` (from the lot's start) and records at `rate` Hz. The
/// recording ends at the goal or after max_time (reached_goal false).
Demonstration DriveAlong(const Lot& lot, const Path& reference, const std::string& style, int goal,
                         const DriverOptions& options = {}, double rate = 10.0);

/// A 64-bit FNV-1a hash of every bit of a recording (determinism tests).
uint64_t HashDemonstration(const Demonstration& demo);

// ---- files ----

inline constexpr const char* kDemoFormat = "apprentice.parking_demonstrations";
/// What a demonstrations file may hold (docs/file-formats.md, Limits): the shipped ones have 2
/// demonstrations of at most 302 samples.
inline constexpr size_t kMaxDemonstrations = 1000;
inline constexpr size_t kMaxDemoSamples = 100000;
inline constexpr int kDemoVersion = 1;

engine::Json DemonstrationsToJson(const std::string& lot_name, const std::vector<Demonstration>& demos);
/// Loads demonstrations recorded in `lot`: every sample's pose must lie on the lot (a
/// demonstration that leaves the lot is an error naming the sample), goals must exist.
Result<std::vector<Demonstration>> LoadDemonstrations(const std::string& path, const Lot& lot);
Status SaveDemonstrations(const std::string& path, const std::string& lot_name,
                          const std::vector<Demonstration>& demos);

/// Checks one demonstration against its lot (the checker's): its goal exists, it has at least
/// two samples, every pose is finite, the car's footprint stays inside the boundary and touches
/// no obstacle at every sample (exact test), and no sample is flagged as a collision. The message
/// is one line naming the demonstration (`index`, style, goal), the sample, its time and what is
/// wrong, e.g. "demonstration 1 (sloppy, goal 0): sample 12 at t = 1.20 s leaves the lot: …".
Status ValidateDemonstration(const CollisionChecker& checker, const Demonstration& demo, int index);
/// ValidateDemonstration of each; the first failure.
Status ValidateDemonstrations(const CollisionChecker& checker, const std::vector<Demonstration>& demos);

/// Triangulates a simple polygon by ear clipping (either orientation); n − 2 triangles.
std::vector<std::array<Vec2, 3>> Triangulate(const std::vector<Vec2>& polygon);

}  // namespace apprentice::tasks::parking
