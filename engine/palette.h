#pragma once
// One meaning per colour across the workbench (issue 20, "Colours and legends"): the scene of every
// task, the feature-space and convergence plots, the imitation gauges and the fleet's tiles name
// their colours by role from here, so amber is always the expert's demonstrations and μ_E, blue
// always what was learned (a learned path, plan or driver, the robot), and so on. Roles, not hues:
// a view asks for "the demonstration colour", never for "orange".
//
// It lives beside the DrawList (engine/draw_list.h), the interface through which tasks hand their
// drawings to the views, so tasks reach it without naming the GUI. Colours are 0xAABBGGRR (as
// Dear ImGui packs them). Hues after Okabe & Ito (colour-blind safe), darkened for white.

#include <cstdint>

#include "engine/draw_list.h"

namespace apprentice::engine::palette {

// ---- what learning is about ----
/// The expert: demonstrations (kept and replayed), their feature expectations μ_E, the expert
/// who drives in imitation learning, the teacher's flights.
inline constexpr uint32_t kDemonstration = PackRgba(235, 160, 0);
/// The parts of a demonstration driven in reverse (the parking lot), same family, darker.
inline constexpr uint32_t kDemonstrationReverse = PackRgba(150, 85, 0);
/// Demonstrations other than the selected one, faint so the world stays readable.
inline constexpr uint32_t kDemonstrationFaint = PackRgba(235, 160, 0, 130);
/// A demonstration being recorded now (not kept yet).
inline constexpr uint32_t kRecording = PackRgba(20, 20, 20);
/// What was learned: the learned path, plan or driver at the timeline, μ of the learner's
/// policy, and the robot (the learned policy driving) in imitation learning.
inline constexpr uint32_t kLearner = PackRgba(0, 100, 180);
/// The parts of a learned path driven in reverse, same family, lighter.
inline constexpr uint32_t kLearnerReverse = PackRgba(86, 180, 233);
/// The robot in imitation learning: the learned policy acting.
inline constexpr uint32_t kRobot = kLearner;
/// A mixture of policies (the projection's convex hull) and its representative.
inline constexpr uint32_t kMixture = PackRgba(0, 140, 100);
/// The margin t of max-margin IRL.
inline constexpr uint32_t kMargin = PackRgba(180, 30, 120);
/// A person at the keys: takes over from the robot, flies or drives by hand.
inline constexpr uint32_t kPerson = PackRgba(110, 70, 170);
/// Danger: a collision, a hit, a bad foothold, a robot's request for help, a threshold.
inline constexpr uint32_t kDanger = PackRgba(215, 25, 28);

// ---- the world's marks ----
/// A goal (the gridworld's star, a goal spot, the terrain's goal).
inline constexpr uint32_t kGoal = PackRgba(255, 205, 0);
/// A start (white, outlined in kInk).
inline constexpr uint32_t kStart = PackRgba(255, 255, 255);
/// The selection and a tool's preview (an outlined obstacle, a lane being drawn).
inline constexpr uint32_t kSelection = PackRgba(0, 175, 200);
/// The thing under the pointer (an outline).
inline constexpr uint32_t kHover = PackRgba(255, 255, 255, 220);
/// Outlines and text on light ground.
inline constexpr uint32_t kInk = PackRgba(20, 20, 20);

/// The colour of compared run `index` (Compare's paths and curves): distinct hues, none of them the
/// demonstration's amber; the first is the learner's blue.
inline constexpr uint32_t CompareColor(int index) {
  constexpr uint32_t kSeries[6] = {PackRgba(0, 100, 180),  PackRgba(210, 80, 0),   PackRgba(0, 140, 100),
                                   PackRgba(180, 30, 120), PackRgba(86, 150, 210), PackRgba(90, 90, 90)};
  return kSeries[((index % 6) + 6) % 6];
}

/// The roles in a plot drawn on the theme's background (the scene's colours are for the tasks'
/// own, light, ground): lighter hues on a dark theme.
struct PlotRoles {
  uint32_t demonstration, learner, trail, mixture, mixture_fill, margin, person, robot, danger;
  uint32_t compare[6];
};

inline constexpr PlotRoles PlotRolesFor(bool dark) {
  if (dark)
    return {PackRgba(245, 185, 30),  PackRgba(90, 180, 240), PackRgba(245, 125, 50),  PackRgba(0, 200, 150),
            PackRgba(0, 200, 150, 44), PackRgba(240, 110, 200), PackRgba(175, 140, 235), PackRgba(90, 180, 240),
            PackRgba(250, 80, 80),
            {PackRgba(90, 180, 240), PackRgba(245, 125, 50), PackRgba(0, 200, 150), PackRgba(240, 110, 200),
             PackRgba(150, 200, 250), PackRgba(200, 200, 200)}};
  return {kDemonstration, kLearner, PackRgba(210, 80, 0), kMixture, PackRgba(0, 158, 115, 40), kMargin, kPerson, kRobot,
          kDanger,
          {CompareColor(0), CompareColor(1), CompareColor(2), CompareColor(3), CompareColor(4), CompareColor(5)}};
}

}  // namespace apprentice::engine::palette
