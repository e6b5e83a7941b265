#pragma once
// Key indices into ImGuiIO::KeysDown shared by both platforms: the GLFW key codes (letters and
// digits are their ASCII upper-case codes), so views and scripts never see GLFW itself.

#include <string>

#include "engine/input.h"

namespace apprentice::gui::keys {

// the key indices are engine/input.h's (tasks read them too)
using namespace engine::keys;

/// Fills ImGuiIO::KeyMap with these indices (the null/headless backend uses it too).
void InstallKeyMap();

/// The index of a key name used by scripts ("left", "ctrl", "a", "f1", "enter", ...); −1 if unknown.
int KeyFromName(const std::string& name);

}  // namespace apprentice::gui::keys
