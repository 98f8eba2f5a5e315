#include "engine/runner/script.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/runner/joint_trajectory_driver.h"
#include "engine/runner/sim_recorder.h"
#include "engine/scene/scene.h"

namespace tb {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* TypeName(const json& v) {
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "boolean";
    case json::value_t::string: return "string";
    case json::value_t::array: return "array";
    case json::value_t::object: return "object";
    case json::value_t::discarded: return "invalid";
    default: return "number";
  }
}

std::string Shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return std::string(TypeName(v)) + " " + s;
}

std::map<std::string, DriverFactory>& Registry() {
  static std::map<std::string, DriverFactory> registry = {{"joint_trajectory", MakeJointTrajectoryDriver}};
  return registry;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

// ---- ScriptBlock ------------------------------------------------------------

struct ScriptBlock::Impl {
  std::string file, prefix;
  json j;
  mutable std::set<std::string> used;
  const json* get(const std::string& key) const {
    used.insert(key);
    auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }
};

ScriptBlock::ScriptBlock(const std::string& file, const std::string& key_prefix, const std::string& json_text)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  impl_->prefix = key_prefix;
  impl_->j = json::parse(json_text);
}
ScriptBlock::~ScriptBlock() = default;
ScriptBlock::ScriptBlock(ScriptBlock&&) noexcept = default;
ScriptBlock& ScriptBlock::operator=(ScriptBlock&&) noexcept = default;

const std::string& ScriptBlock::file() const { return impl_->file; }
std::string ScriptBlock::place(const std::string& key) const {
  return impl_->prefix.empty() ? key : impl_->prefix + "." + key;
}
bool ScriptBlock::has(const std::string& key) const { return impl_->j.contains(key); }

std::string ScriptBlock::string(const std::string& key) const {
  const json* v = impl_->get(key);
  if (!v) ThrowUserError(file(), place(key), "missing; add \"" + key + "\": \"...\"");
  if (!v->is_string()) ThrowUserError(file(), place(key), "expected a string, got " + Shown(*v));
  return v->get<std::string>();
}

std::string ScriptBlock::string(const std::string& key, const std::string& fallback) const {
  return impl_->j.contains(key) ? string(key) : (impl_->get(key), fallback);
}

double ScriptBlock::number(const std::string& key) const {
  const json* v = impl_->get(key);
  if (!v) ThrowUserError(file(), place(key), "missing; add \"" + key + "\": <number>");
  if (!v->is_number() || !std::isfinite(v->get<double>()))
    ThrowUserError(file(), place(key), "expected a number, got " + Shown(*v));
  return v->get<double>();
}

double ScriptBlock::number(const std::string& key, double fallback) const {
  return impl_->j.contains(key) ? number(key) : (impl_->get(key), fallback);
}

bool ScriptBlock::boolean(const std::string& key, bool fallback) const {
  const json* v = impl_->get(key);
  if (!v) return fallback;
  if (!v->is_boolean()) ThrowUserError(file(), place(key), "expected true or false, got " + Shown(*v));
  return v->get<bool>();
}

std::string ScriptBlock::path(const std::string& key) const {
  std::string p = string(key);
  fs::path full = fs::path(p).is_absolute() ? fs::path(p) : fs::path(file()).parent_path() / p;
  if (!fs::is_regular_file(full))
    ThrowUserError(file(), place(key),
                   "file not found: " + full.lexically_normal().string() +
                       " (paths are relative to the script's folder)");
  return full.lexically_normal().string();
}

void ScriptBlock::finish() const {
  for (auto it = impl_->j.begin(); it != impl_->j.end(); ++it)
    if (!impl_->used.count(it.key())) {
      std::vector<std::string> known(impl_->used.begin(), impl_->used.end());
      ThrowUserError(file(), place(it.key()), "unknown key; known keys here: " + Join(known));
    }
}

// ---- driver registry ----------------------------------------------------------

void RegisterReplayDriver(const std::string& type, DriverFactory factory) { Registry()[type] = std::move(factory); }

std::vector<std::string> ReplayDriverTypes() {
  std::vector<std::string> v;
  for (const auto& [k, f] : Registry()) v.push_back(k);
  return v;
}

std::string ReplayScript::runName() const { return name + "-" + std::to_string(sweep_index); }

std::unique_ptr<Task> ReplayScript::makeTask() const {
  auto it = Registry().find(driver_type);
  if (it == Registry().end())
    ThrowUserError(file, "driver.type", "unknown driver '" + driver_type + "'; use one of " + Join(ReplayDriverTypes()));
  ScriptBlock block(file, "driver", driver_json);
  block.string("type");
  std::unique_ptr<Task> d = it->second(block);
  block.finish();
  return d;
}

// ---- script parsing -------------------------------------------------------------

namespace {

const std::vector<std::string> kTopKeys = {"version", "description", "scene", "seed", "duration_s", "timestep",
                                           "driver", "record", "record_every_steps", "links", "contact_pairs",
                                           "export", "sweep"};

std::vector<std::string> StringList(const json& j, const std::string& file, const std::string& key) {
  if (!j.is_array()) ThrowUserError(file, key, "expected an array of strings, got " + Shown(j));
  std::vector<std::string> v;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string())
      ThrowUserError(file, key + "[" + std::to_string(i) + "]", "expected a string, got " + Shown(j[i]));
    v.push_back(j[i].get<std::string>());
  }
  return v;
}

// One sweep point (or the whole script) into a ReplayScript.
ReplayScript ParseOne(const json& j, const std::string& path) {
  ReplayScript s;
  s.file = path;
  s.name = fs::path(path).stem().string();
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find(kTopKeys.begin(), kTopKeys.end(), it.key()) == kTopKeys.end())
      ThrowUserError(path, it.key(), "unknown key; known keys: " + Join(kTopKeys));
  if (j.contains("description") && !j["description"].is_string())
    ThrowUserError(path, "description", "expected a string, got " + Shown(j["description"]));

  // scene: a path relative to the script, else a bundled scene name
  if (!j.contains("scene")) ThrowUserError(path, "scene", "missing; add \"scene\": \"bed_bathing\" (or a scene file)");
  if (!j["scene"].is_string()) ThrowUserError(path, "scene", "expected a string, got " + Shown(j["scene"]));
  const std::string scene = j["scene"].get<std::string>();
  fs::path rel = fs::path(path).parent_path() / scene;
  if (!fs::path(scene).is_absolute() && fs::is_regular_file(rel)) {
    s.scene_path = rel.lexically_normal().string();
  } else {
    s.scene_path = ResolveScenePath(scene);
    if (!fs::is_regular_file(s.scene_path))
      ThrowUserError(path, "scene", "scene '" + scene + "' not found (tried " + rel.lexically_normal().string() +
                                        " and " + s.scene_path + "); give a bundled scene name or a path");
  }

  if (j.contains("seed")) {
    const json& v = j["seed"];
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0))
      ThrowUserError(path, "seed", "expected a non-negative integer, got " + Shown(v));
    s.seed = v.get<uint64_t>();
  }
  auto number = [&](const char* key, double fallback, double lo, double hi, const char* hint) {
    if (!j.contains(key)) return fallback;
    const json& v = j[key];
    if (!v.is_number()) ThrowUserError(path, key, std::string("expected a number, got ") + Shown(v));
    double x = v.get<double>();
    if (!(x > lo) || !(x <= hi)) ThrowUserError(path, key, hint);
    return x;
  };
  s.timestep = number("timestep", 0.001, 0.0, 0.05, "must be in (0, 0.05] s, e.g. 0.001");
  double duration = number("duration_s", 0.0, 0.0, 1e5, "must be in (0, 100000] s");
  if (j.contains("record_every_steps")) {
    const json& v = j["record_every_steps"];
    if (!v.is_number_integer() || v.get<int64_t>() < 1 || v.get<int64_t>() > 1000000)
      ThrowUserError(path, "record_every_steps", "expected a whole number >= 1, got " + Shown(v));
    s.record_every_steps = v.get<int>();
  }

  if (!j.contains("driver"))
    ThrowUserError(path, "driver", "missing; add \"driver\": {\"type\": \"joint_trajectory\", ...}");
  const json& d = j["driver"];
  if (!d.is_object()) ThrowUserError(path, "driver", "expected an object, got " + Shown(d));
  if (!d.contains("type") || !d["type"].is_string())
    ThrowUserError(path, "driver.type", "missing or not a string; use one of " + Join(ReplayDriverTypes()));
  s.driver_type = d["type"].get<std::string>();
  s.driver_json = d.dump();
  std::unique_ptr<Task> task = s.makeTask();  // validates the block and its files
  s.duration_s = duration > 0 ? duration : task->endsByItself() ? 0.0 : task->duration();
  if (!(s.duration_s > 0) && !task->endsByItself())
    ThrowUserError(path, "duration_s", "missing and the driver has no natural length; add \"duration_s\": <seconds>");

  if (j.contains("record")) {
    s.record = StringList(j["record"], path, "record");
    for (size_t i = 0; i < s.record.size(); ++i)
      if (!IsBuiltinStreamCategory(s.record[i])) {
        std::vector<std::string> cats(std::begin(kBuiltinStreamCategories), std::end(kBuiltinStreamCategories));
        ThrowUserError(path, "record[" + std::to_string(i) + "]",
                       "unknown stream '" + s.record[i] + "'; use one of " + Join(cats));
      }
  }
  if (j.contains("links")) s.links = StringList(j["links"], path, "links");
  if (j.contains("contact_pairs")) {
    const json& cp = j["contact_pairs"];
    if (!cp.is_array()) ThrowUserError(path, "contact_pairs", "expected an array of [group, group] pairs, got " + Shown(cp));
    for (size_t i = 0; i < cp.size(); ++i) {
      std::vector<std::string> p = StringList(cp[i], path, "contact_pairs[" + std::to_string(i) + "]");
      if (p.size() != 2)
        ThrowUserError(path, "contact_pairs[" + std::to_string(i) + "]", "expected two group names, e.g. [\"tool\", \"person\"]");
      s.contact_pairs.emplace_back(p[0], p[1]);
    }
  }
  if (j.contains("export")) {
    const json& ex = j["export"];
    if (!ex.is_array()) ThrowUserError(path, "export", "expected an array of {\"format\", \"path\"}, got " + Shown(ex));
    for (size_t i = 0; i < ex.size(); ++i) {
      const std::string key = "export[" + std::to_string(i) + "]";
      ScriptBlock b(path, key, ex[i].is_object() ? ex[i].dump() : "{}");
      if (!ex[i].is_object()) ThrowUserError(path, key, "expected an object {\"format\": \"csv\", \"path\": \"...\"}");
      ScriptExport e;
      std::string fmt = b.string("format");
      try {
        e.format = ParseExportFormat(fmt);
      } catch (const UserError&) {
        ThrowUserError(path, key + ".format", "unknown format '" + fmt + "'; use csv, hdf5 or json");
      }
      e.path = b.string("path");
      b.finish();
      fs::path ep(e.path);
      if (e.path.empty() || ep.is_absolute() || ep.lexically_normal().string().rfind("..", 0) == 0)
        ThrowUserError(path, key + ".path", "must be a relative path inside the run folder, e.g. \"export/run.h5\"");
      s.exports.push_back(e);
    }
  }
  return s;
}

// Sets "a.b.c" in j; throws when the path does not name a settable key.
void SetPath(json& j, const std::string& key, const json& value, const std::string& file) {
  json* cur = &j;
  size_t start = 0;
  while (true) {
    size_t dot = key.find('.', start);
    std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty() || !cur->is_object())
      ThrowUserError(file, "sweep." + key, "not a key path into an object of the script, e.g. \"driver.time_scale\"");
    if (dot == std::string::npos) {
      (*cur)[part] = value;
      return;
    }
    if (!cur->contains(part))
      ThrowUserError(file, "sweep." + key, "'" + part + "' is not in the script; sweep keys must name existing blocks");
    cur = &(*cur)[part];
    start = dot + 1;
  }
}

}  // namespace

std::vector<ReplayScript> ParseReplayScript(const std::string& text, const std::string& path) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    size_t line = 1 + size_t(std::count(text.begin(), text.begin() + std::min(text.size(), size_t(e.byte ? e.byte - 1 : 0)), '\n'));
    ThrowUserError(path, "line " + std::to_string(line), "invalid JSON; check commas, quotes and brackets");
  }
  if (!j.is_object()) ThrowUserError(path, "", "expected a JSON object {\"version\": 1, ...}");
  if (!j.contains("version")) ThrowUserError(path, "version", "missing; add \"version\": 1");
  if (!j["version"].is_number_integer())
    ThrowUserError(path, "version", "expected an integer, got " + Shown(j["version"]));
  const int version = j["version"].get<int>();
  if (version > kScriptVersion)
    ThrowUserError(path, "version", "version " + std::to_string(version) + " is newer than this teachbench reads (" +
                                        std::to_string(kScriptVersion) + "); update teachbench");
  if (version < 1) ThrowUserError(path, "version", "must be 1");

  // the sweep: keys (alphabetical) and their value lists
  std::vector<std::pair<std::string, std::vector<json>>> axes;
  if (j.contains("sweep")) {
    const json& sw = j["sweep"];
    if (!sw.is_object()) ThrowUserError(path, "sweep", "expected an object {\"driver.time_scale\": [1.5, 2, 3]}, got " + Shown(sw));
    for (auto it = sw.begin(); it != sw.end(); ++it) {
      if (it.key() == "sweep" || it.key() == "version" || it.key().rfind("sweep.", 0) == 0)
        ThrowUserError(path, "sweep." + it.key(), "cannot be swept");
      if (!it->is_array() || it->empty())
        ThrowUserError(path, "sweep." + it.key(), "expected a non-empty array of values, got " + Shown(*it));
      axes.emplace_back(it.key(), std::vector<json>(it->begin(), it->end()));
    }
  }
  size_t count = 1;
  for (const auto& a : axes) {
    count *= a.second.size();
    if (count > 100000) ThrowUserError(path, "sweep", "more than 100000 points; split the sweep");
  }
  json base = j;
  base.erase("sweep");
  std::vector<ReplayScript> out;
  for (size_t i = 0; i < count; ++i) {
    json point = base;
    std::vector<std::pair<std::string, std::string>> values;
    size_t rest = i;
    // last key varies fastest
    std::vector<size_t> idx(axes.size());
    for (size_t a = axes.size(); a-- > 0;) {
      idx[a] = rest % axes[a].second.size();
      rest /= axes[a].second.size();
    }
    for (size_t a = 0; a < axes.size(); ++a) {
      SetPath(point, axes[a].first, axes[a].second[idx[a]], path);
      values.emplace_back(axes[a].first, axes[a].second[idx[a]].dump());
    }
    try {
      ReplayScript s = ParseOne(point, path);
      s.sweep_index = int(i);
      s.sweep_count = int(count);
      s.sweep_values = values;
      out.push_back(std::move(s));
    } catch (const UserError& e) {
      if (values.empty()) throw;
      std::string where;
      for (const auto& [k, v] : values) where += (where.empty() ? "" : ", ") + k + " = " + v;
      throw UserError(std::string(e.what()) + " (sweep point " + std::to_string(i) + ": " + where + ")");
    }
  }
  return out;
}

std::vector<ReplayScript> LoadReplayScript(const std::string& path) {
  if (!fs::is_regular_file(path))
    ThrowUserError(path, "", "script file not found; give the path of a replay script such as assets/scripts/joint_replay.json");
  return ParseReplayScript(ReadFile(path), path);
}

}  // namespace tb
