#include "ui/gui_settings.h"

#include <cstdlib>
#include <filesystem>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/scene/scene.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
constexpr const char* kFormat = "teachbench-gui-settings";

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : std::string();
}

}  // namespace

std::string DefaultConfigDir() {
  if (std::string x = Env("XDG_CONFIG_HOME"); !x.empty()) return x + "/teachbench";
  if (std::string h = Env("HOME"); !h.empty()) return h + "/.config/teachbench";
  return (fs::temp_directory_path() / "teachbench-config").string();
}

std::string DefaultOutputDir() {
  if (std::string x = Env("TEACHBENCH_OUTPUT_DIR"); !x.empty()) return x;
  // a checkout: recordings/ beside the assets, with the README that says so
  std::error_code ec;
  const fs::path assets = fs::absolute(AssetsDir(), ec);
  const fs::path checkout = assets.parent_path() / "recordings";
  if (!ec && Exists(checkout / "README.md") && ::access(checkout.c_str(), W_OK) == 0) return checkout.string();
  if (std::string x = Env("XDG_DATA_HOME"); !x.empty()) return x + "/teachbench";
  if (std::string h = Env("HOME"); !h.empty()) return h + "/.local/share/teachbench";
  return (fs::temp_directory_path() / "teachbench").string();
}

std::string GuiSettingsPath(const std::string& config_dir) { return config_dir + "/settings.json"; }

void MakeParentFolders(const std::string& path) {
  std::error_code ec;
  const fs::path parent = fs::absolute(path, ec).parent_path();
  if (ec || parent.empty() || IsFolder(parent)) return;
  fs::create_directories(parent, ec);
  if (ec) ThrowUserError(path, "", "cannot create its folder " + parent.string() + ": " + ec.message());
}

GuiSettings LoadGuiSettings(const std::string& config_dir, std::string* warning) {
  GuiSettings s;
  const std::string path = GuiSettingsPath(config_dir), old = config_dir + "/recent.json";
  try {
    if (!Exists(path)) {
      // teachbench before settings.json kept only the recent files
      if (Exists(old)) {
        const JsonValue j = JsonDocument::Load(old).root();
        CheckFormatVersion(j, "teachbench-recent-files", 1, FormatKey::kOptional);
        s.recent_scenes = j.strings("files");
        j.finishAll();
      }
      return s;
    }
    const JsonDocument doc = JsonDocument::Load(path);
    const JsonValue j = doc.root();
    CheckFormatVersion(j, kFormat, GuiSettings::kVersion);
    GuiSettings r;
    if (const JsonValue v = j.find("recent_scenes")) r.recent_scenes = v.asStrings();
    r.output_dir = j.string("output_dir", "");
    if (const JsonValue w = j.find("window")) {
      r.window_width = int(w.integer("width", 0, 0, 16384));
      r.window_height = int(w.integer("height", 0, 0, 16384));
      r.side_panel = w.boolean("side_panel", true);
      r.status_bar = w.boolean("status_bar", true);
      r.tab = w.string("tab", "");
      if (const JsonValue h = w.find("hidden_tabs")) r.hidden_tabs = h.asStrings();
    }
    if (const JsonValue p = j.find("panels")) {
      for (const JsonValue& m : p.members()) r.panels[m.key()] = m.asString();
    }
    j.finishAll("this is the GUI's own settings file; delete it to start afresh");
    s = std::move(r);
  } catch (const UserError& e) {
    if (warning) *warning = std::string(e.what()) + " (using the defaults)";
    return GuiSettings{};
  }
  return s;
}

void SaveGuiSettings(const std::string& config_dir, const GuiSettings& s) {
  std::error_code ec;
  fs::create_directories(config_dir, ec);
  if (ec) ThrowUserError(config_dir, "", "cannot create the config folder: " + ec.message());
  nlohmann::json j = {{"format", kFormat}, {"version", GuiSettings::kVersion}, {"recent_scenes", s.recent_scenes}};
  if (!s.output_dir.empty()) j["output_dir"] = s.output_dir;
  nlohmann::json w = {{"side_panel", s.side_panel}, {"status_bar", s.status_bar}, {"hidden_tabs", s.hidden_tabs}};
  if (s.window_width > 0 && s.window_height > 0) {
    w["width"] = s.window_width;
    w["height"] = s.window_height;
  }
  if (!s.tab.empty()) w["tab"] = s.tab;
  j["window"] = w;
  j["panels"] = s.panels;
  WriteFileAtomic(GuiSettingsPath(config_dir), j.dump(2) + "\n");
}

}  // namespace tb
