// What the GUI remembers between runs, in the user's config folder
// ($XDG_CONFIG_HOME/teachbench/settings.json, versioned): recent scenes, the
// output folder the panels write their defaults into, the window layout and a
// few values per panel (the TeachMe models folder, the last teaching session).
//
//   {"format": "teachbench-gui-settings", "version": 1,
//    "recent_scenes": ["/abs/bed_bathing.json", ...],
//    "output_dir": "/home/me/teachbench",          (optional; "" = the default)
//    "window": {"width": 1280, "height": 720, "side_panel": true, "status_bar": true,
//               "tab": "Teach", "hidden_tabs": ["Robot"]},
//    "panels": {"teach.models": "...", "teach.session": "..."}}
//
// Also where the panels' defaults go when the user has picked no folder:
// DefaultOutputDir() is $TEACHBENCH_OUTPUT_DIR when set, else the checkout's recordings/ folder (the top-level
// folder meant for what a user makes) when the program runs from a checkout,
// else $XDG_DATA_HOME/teachbench (~/.local/share/teachbench). Never the
// working folder.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace tb {

struct GuiSettings {
  static constexpr int kVersion = 1;
  std::vector<std::string> recent_scenes;
  std::string output_dir;  // "" = DefaultOutputDir()
  int window_width = 0, window_height = 0;  // 0 = not saved yet
  bool side_panel = true, status_bar = true;
  std::string tab;                       // the side panel's tab at exit ("" none)
  std::vector<std::string> hidden_tabs;  // tabs unticked in View
  std::map<std::string, std::string> panels;  // "teach.models" -> a folder, ...
};

// $XDG_CONFIG_HOME/teachbench, else $HOME/.config/teachbench.
std::string DefaultConfigDir();
// See above; created on first use by the caller.
std::string DefaultOutputDir();

// Reads DIR/settings.json (or, when only the older DIR/recent.json exists, its
// recent files). A missing file gives the defaults. A bad file gives the
// defaults and `*warning` says why in one line ("FILE: line 3: window.width:
// ..."); the GUI starts either way.
GuiSettings LoadGuiSettings(const std::string& config_dir, std::string* warning);
// Writes DIR/settings.json atomically (creating DIR). Throws UserError.
void SaveGuiSettings(const std::string& config_dir, const GuiSettings& settings);
std::string GuiSettingsPath(const std::string& config_dir);

// Creates the folders above `path` that are missing (the GUI writes its
// defaults into folders that may not exist yet). Throws UserError naming the
// path when it cannot.
void MakeParentFolders(const std::string& path);

}  // namespace tb
