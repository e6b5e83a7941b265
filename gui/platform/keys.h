#pragma once
// Key indices into ImGuiIO::KeysDown shared by both platforms: the GLFW key codes (letters and
// digits are their ASCII upper-case codes), so views and scripts never see GLFW itself.

#include <string>

namespace apprentice::gui::keys {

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

/// Fills ImGuiIO::KeyMap with these indices (the null/headless backend uses it too).
void InstallKeyMap();

/// The index of a key name used by scripts ("left", "ctrl", "a", "f1", "enter", ...); −1 if unknown.
int KeyFromName(const std::string& name);

}  // namespace apprentice::gui::keys
