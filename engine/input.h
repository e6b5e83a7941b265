#pragma once
// A person's keyboard as tasks see it: key indices (the GLFW key codes; letters and digits are
// their ASCII upper-case codes) and the keys held and pressed in one frame. The platform layer
// (gui/platform/keys.h) maps its backend onto these, so tasks, scripts and tests never see GLFW,
// and a task's HumanControl turns the same KeyInput into actions whether a person, a script or a
// unit test presses the keys.

#include <vector>

namespace apprentice::engine {

namespace keys {
inline constexpr int kSpace = 32;
inline constexpr int kEscape = 256;
inline constexpr int kEnter = 257;
inline constexpr int kTab = 258;
inline constexpr int kBackspace = 259;
inline constexpr int kInsert = 260;
inline constexpr int kDelete = 261;
inline constexpr int kRight = 262;
inline constexpr int kLeft = 263;
inline constexpr int kDown = 264;
inline constexpr int kUp = 265;
inline constexpr int kPageUp = 266;
inline constexpr int kPageDown = 267;
inline constexpr int kHome = 268;
inline constexpr int kEnd = 269;
inline constexpr int kF1 = 290;
inline constexpr int kKeypadEnter = 335;
inline constexpr int kLeftShift = 340;
inline constexpr int kLeftControl = 341;
inline constexpr int kLeftAlt = 342;
inline constexpr int kLeftSuper = 343;
inline constexpr int kRightShift = 344;
inline constexpr int kRightControl = 345;
inline constexpr int kRightAlt = 346;
inline constexpr int kRightSuper = 347;
}  // namespace keys

/// The keys the scene passes to a task each frame (only while no text field has the keyboard
/// and no popup is open): the arrows (or W/S/A/D) held now, and the keys pressed this frame (with
/// repeats). L, K, 0, F1 and Ctrl+… stay the workbench's (learn, step, fit, help, files, undo).
struct KeyInput {
  bool up = false, down = false, left = false, right = false;  ///< arrows or W/S/A/D
  bool shift = false, ctrl = false;
  std::vector<int> pressed;  ///< key indices of keys:: ('A'..'Z', keys::kEnter, ...)
  bool Pressed(int key) const {
    for (int k : pressed)
      if (k == key) return true;
    return false;
  }
};

}  // namespace apprentice::engine
