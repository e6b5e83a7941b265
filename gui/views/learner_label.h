#pragma once
// How the Learn tab's closed learner combo writes a learner's label in the room it has (ImGui:
// the current font measures it; UI thread).

#include <string>

namespace apprentice::gui {

/// The learner's label as the Learn tab's closed combo shows it in `room_px` of width: whole when
/// it fits, else without its citation ("Maximum entropy IRL (Ziebart et al. 2008)" → "Maximum
/// entropy IRL"); the whole stays in the combo's tooltip and its open list.
std::string FittingLearnerLabel(const std::string& label, float room_px);

}  // namespace apprentice::gui
