#include "gui/platform/keys.h"

#include <imgui.h>

#include <cctype>
#include <map>

namespace apprentice::gui::keys {

void InstallKeyMap() {
  ImGuiIO& io = ImGui::GetIO();
  io.KeyMap[ImGuiKey_Tab] = kTab;
  io.KeyMap[ImGuiKey_LeftArrow] = kLeft;
  io.KeyMap[ImGuiKey_RightArrow] = kRight;
  io.KeyMap[ImGuiKey_UpArrow] = kUp;
  io.KeyMap[ImGuiKey_DownArrow] = kDown;
  io.KeyMap[ImGuiKey_PageUp] = kPageUp;
  io.KeyMap[ImGuiKey_PageDown] = kPageDown;
  io.KeyMap[ImGuiKey_Home] = kHome;
  io.KeyMap[ImGuiKey_End] = kEnd;
  io.KeyMap[ImGuiKey_Insert] = kInsert;
  io.KeyMap[ImGuiKey_Delete] = kDelete;
  io.KeyMap[ImGuiKey_Backspace] = kBackspace;
  io.KeyMap[ImGuiKey_Space] = kSpace;
  io.KeyMap[ImGuiKey_Enter] = kEnter;
  io.KeyMap[ImGuiKey_Escape] = kEscape;
  io.KeyMap[ImGuiKey_KeyPadEnter] = kKeypadEnter;
  io.KeyMap[ImGuiKey_A] = 'A';
  io.KeyMap[ImGuiKey_C] = 'C';
  io.KeyMap[ImGuiKey_V] = 'V';
  io.KeyMap[ImGuiKey_X] = 'X';
  io.KeyMap[ImGuiKey_Y] = 'Y';
  io.KeyMap[ImGuiKey_Z] = 'Z';
}

int KeyFromName(const std::string& raw) {
  std::string name;
  for (char c : raw) name.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  static const std::map<std::string, int> kNames{
      {"space", kSpace},     {"escape", kEscape},   {"esc", kEscape},       {"enter", kEnter},
      {"return", kEnter},    {"tab", kTab},         {"backspace", kBackspace}, {"insert", kInsert},
      {"delete", kDelete},   {"del", kDelete},      {"right", kRight},      {"left", kLeft},
      {"down", kDown},       {"up", kUp},           {"pageup", kPageUp},    {"pagedown", kPageDown},
      {"home", kHome},       {"end", kEnd},         {"f1", kF1},            {"shift", kLeftShift},
      {"ctrl", kLeftControl}, {"control", kLeftControl}, {"alt", kLeftAlt}, {"super", kLeftSuper}};
  if (auto it = kNames.find(name); it != kNames.end()) return it->second;
  if (name.size() == 1 && std::isalnum(static_cast<unsigned char>(name[0])))
    return std::toupper(static_cast<unsigned char>(name[0]));
  if (name.size() >= 2 && name[0] == 'f' && std::isdigit(static_cast<unsigned char>(name[1]))) {
    const int n = std::stoi(name.substr(1));
    if (n >= 1 && n <= 12) return kF1 + n - 1;
  }
  if (name == "plus" || name == "=") return '=';
  if (name == "minus" || name == "-") return '-';
  return -1;
}

}  // namespace apprentice::gui::keys
