#include "engine/runner/script.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/runner/joint_trajectory_driver.h"
#include "engine/runner/sim_recorder.h"
#include "engine/scene/scene.h"

namespace tb {

namespace fs = std::filesystem;

namespace {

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

// ---- driver registry ----------------------------------------------------------

void RegisterReplayDriver(const std::string& type, DriverFactory factory) { Registry()[type] = std::move(factory); }

std::vector<std::string> ReplayDriverTypes() {
  std::vector<std::string> v;
  for (const auto& [k, f] : Registry()) v.push_back(k);
  return v;
}

ConfigSource BlockSource(const ScriptBlock& b) {
  ConfigSource s;
  s.file = b.file();
  s.place = [b](const std::string& key) { return b.place(key); };
  return s;
}

struct PreparedTask {
  std::mutex mutex;
  std::unique_ptr<Task> task;
};

std::string ReplayScript::runName() const { return name + "-" + std::to_string(sweep_index); }

void ReplayScript::setTask(std::unique_ptr<Task> task) {
  prepared = std::make_shared<PreparedTask>();
  prepared->task = std::move(task);
}

const Task* ReplayScript::preparedTask() const {
  if (!prepared) return nullptr;
  std::lock_guard<std::mutex> lock(prepared->mutex);
  return prepared->task.get();
}

std::unique_ptr<Task> ReplayScript::makeTask() const {
  if (prepared) {
    std::lock_guard<std::mutex> lock(prepared->mutex);
    if (prepared->task) return std::move(prepared->task);
  }
  if (build) return build();
  if (!driver) throw std::logic_error("ReplayScript::makeTask: the script was not read by ParseReplayScript");
  auto it = Registry().find(driver_type);
  if (it == Registry().end())
    ThrowUserError(file, driver.place("type"),
                   "unknown driver '" + driver_type + "'; " +
                       (DidYouMean(driver_type, ReplayDriverTypes()).empty()
                            ? std::string()
                            : DidYouMean(driver_type, ReplayDriverTypes()) + " ") +
                       "use one of " + Join(ReplayDriverTypes()));
  driver.string("type");
  std::unique_ptr<Task> d = it->second(driver);
  driver.finish();
  return d;
}

// ---- script parsing -------------------------------------------------------------

namespace {

const std::vector<std::string> kTopKeys = {"format", "version", "description", "scene", "seed", "duration_s",
                                           "timestep", "stepper", "driver", "record", "record_every_steps",
                                           "links", "contact_pairs", "export", "sweep"};

// One sweep point (or the whole script) into a ReplayScript; its task is
// built (checked, files read) and kept when `keep_task`.
ReplayScript ParseOne(const JsonValue& j, const std::string& path, bool keep_task) {
  ReplayScript s;
  s.file = path;
  s.name = fs::path(path).stem().string();
  j.allowKeys(kTopKeys);  // a misspelt key first, with the known ones in this order
  j.finish();
  if (j.has("description")) j.string("description");

  // scene: a path relative to the script, else a bundled scene name
  const JsonValue sv = j.find("scene");
  if (!sv) j.fail("scene", "missing; add \"scene\": \"bed_bathing\" (or a scene file)");
  const std::string scene = sv.asString();
  fs::path rel = fs::path(path).parent_path() / scene;
  std::error_code ec;  // a name too long for the file system is "not found", not an exception
  if (!fs::path(scene).is_absolute() && fs::is_regular_file(rel, ec)) {
    s.scene_path = rel.lexically_normal().string();
  } else {
    s.scene_path = ResolveScenePath(scene);
    if (!fs::is_regular_file(s.scene_path, ec))
      sv.fail("scene '" + scene + "' not found (tried " + rel.lexically_normal().string() + " and " + s.scene_path +
              "); give a bundled scene name or a path");
  }

  if (JsonValue v = j.find("seed")) s.seed = v.asUnsigned();
  auto number = [&](const char* key, double fallback, double lo, double hi, const char* hint) {
    const JsonValue v = j.find(key);
    if (!v) return fallback;
    const double x = v.asNumber();
    if (!(x > lo) || !(x <= hi)) v.fail(hint);
    return x;
  };
  s.timestep = number("timestep", 0.001, 0.0, 0.05, "must be in (0, 0.05] s, e.g. 0.001");
  double duration = number("duration_s", 0.0, 0.0, 1e5, "must be in (0, 100000] s");
  if (JsonValue v = j.find("stepper")) {
    try {
      s.stepper = ParseStepper(v.asString());
    } catch (const std::invalid_argument& e) {
      v.fail(e.what());
    }
  }
  if (JsonValue v = j.find("record_every_steps")) s.record_every_steps = int(v.asInteger(1, 1000000));

  const JsonValue d = j.find("driver");
  if (!d) j.fail("driver", "missing; add \"driver\": {\"type\": \"joint_trajectory\", ...}");
  if (!d.isObject()) d.fail("expected an object, got " + d.shown());
  const JsonValue type = d.find("type");
  if (!type.isString()) d.fail("type", "missing or not a string; use one of " + Join(ReplayDriverTypes()));
  s.driver_type = type.asString();
  s.driver_json = d.dump();
  s.driver = d;
  std::unique_ptr<Task> task = s.makeTask();  // checks the block and reads its files
  s.duration_s = duration > 0 ? duration : task->endsByItself() ? 0.0 : task->duration();
  if (!(s.duration_s > 0) && !task->endsByItself())
    j.fail("duration_s", "missing and the driver has no natural length; add \"duration_s\": <seconds>");

  if (JsonValue r = j.find("record")) {
    s.record = r.asStrings();
    for (size_t i = 0; i < s.record.size(); ++i)
      if (!IsBuiltinStreamCategory(s.record[i])) {
        std::vector<std::string> cats(std::begin(kBuiltinStreamCategories), std::end(kBuiltinStreamCategories));
        const std::string near = DidYouMean(s.record[i], cats);
        r[i].fail("unknown stream '" + s.record[i] + "'; " + (near.empty() ? "" : near + " ") + "use one of " +
                  Join(cats));
      }
  }
  if (JsonValue l = j.find("links")) s.links = l.asStrings();
  if (JsonValue cp = j.find("contact_pairs")) {
    if (!cp.isArray()) cp.fail("expected an array of [group, group] pairs, got " + cp.shown());
    for (const JsonValue& pair : cp.elements()) {
      std::vector<std::string> p = pair.asStrings();
      if (p.size() != 2) pair.fail("expected two group names, e.g. [\"tool\", \"person\"]");
      s.contact_pairs.emplace_back(p[0], p[1]);
    }
  }
  if (JsonValue ex = j.find("export")) {
    if (!ex.isArray()) ex.fail("expected an array of {\"format\", \"path\"}, got " + ex.shown());
    for (const JsonValue& b : ex.elements()) {
      if (!b.isObject()) b.fail("expected an object {\"format\": \"csv\", \"path\": \"...\"}");
      ScriptExport e;
      std::string fmt = b.string("format");
      try {
        e.format = ParseExportFormat(fmt);
      } catch (const UserError&) {
        b.fail("format", "unknown format '" + fmt + "'; use csv, hdf5 or json");
      }
      e.path = b.string("path");
      b.finish();
      fs::path ep(e.path);
      if (e.path.empty() || ep.is_absolute() || ep.lexically_normal().string().rfind("..", 0) == 0)
        b.fail("path", "must be a relative path inside the run folder, e.g. \"export/run.h5\"");
      s.exports.push_back(e);
    }
  }
  if (JsonValue sw = j.find("sweep")) sw.allowAnyKeys();  // its values are checked where they land
  j.finishAll();
  s.top = j;
  if (keep_task) s.setTask(std::move(task));
  return s;
}

// `doc` with the value of one sweep axis set at its key path ("driver.time_scale").
JsonDocument SetPath(const JsonDocument& doc, const JsonValue& axis, const JsonValue& value) {
  std::vector<std::string> parts;
  const std::string& key = axis.key();
  for (size_t start = 0;;) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  JsonValue cur = doc.root();
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].empty() || !cur.isObject())
      axis.fail("not a key path into an object of the script, e.g. \"driver.time_scale\"");
    if (i + 1 == parts.size()) break;
    if (!cur.has(parts[i]))
      axis.fail("'" + parts[i] + "' is not in the script; sweep keys must name existing blocks");
    cur = cur.get(parts[i]);
  }
  return doc.withMember(parts, value);
}

}  // namespace

std::vector<ReplayScript> ParseReplayScript(const std::string& text, const std::string& path, int point) {
  const JsonDocument doc = JsonDocument::Parse(text, path);
  const JsonValue j = doc.root();
  if (j.isObject()) j.allowKeys(kTopKeys);  // listed in this order by an unknown key's message
  CheckFormatVersion(j, "teachbench-replay-script", kScriptVersion, FormatKey::kOptional);

  // the sweep: keys (alphabetical) and their value lists
  std::vector<std::pair<JsonValue, std::vector<JsonValue>>> axes;
  if (JsonValue sw = j.find("sweep")) {
    if (!sw.isObject()) sw.fail("expected an object {\"driver.time_scale\": [1.5, 2, 3]}, got " + sw.shown());
    std::vector<JsonValue> members = sw.members();
    std::sort(members.begin(), members.end(), [](const JsonValue& a, const JsonValue& b) { return a.key() < b.key(); });
    for (const JsonValue& axis : members) {
      const std::string& key = axis.key();
      if (key == "sweep" || key == "version" || key == "format" || key.rfind("sweep.", 0) == 0)
        axis.fail("cannot be swept");
      if (!axis.isArray() || axis.empty()) axis.fail("expected a non-empty array of values, got " + axis.shown());
      axes.emplace_back(axis, axis.elements());
    }
  }
  size_t count = 1;
  for (const auto& a : axes) {
    count *= a.second.size();
    if (count > 100000) j.fail("sweep", "more than 100000 points; split the sweep");
  }
  if (point != kAllSweepPoints && (point < 0 || size_t(point) >= count))
    ThrowUserError("--index", "", std::to_string(point) + " is out of range; " + path + " has " +
                                      std::to_string(count) + " sweep points, numbered 0.." + std::to_string(count - 1));
  std::vector<ReplayScript> out;
  for (size_t i = 0; i < count; ++i) {
    if (point != kAllSweepPoints && i != size_t(point)) continue;
    JsonDocument doc_point = doc;
    std::vector<std::pair<std::string, std::string>> values;
    size_t rest = i;
    // last key varies fastest
    std::vector<size_t> idx(axes.size());
    for (size_t a = axes.size(); a-- > 0;) {
      idx[a] = rest % axes[a].second.size();
      rest /= axes[a].second.size();
    }
    for (size_t a = 0; a < axes.size(); ++a) {
      const JsonValue& value = axes[a].second[idx[a]];
      doc_point = SetPath(doc_point, axes[a].first, value);
      values.emplace_back(axes[a].first.key(), value.dump());
    }
    try {
      ReplayScript s = ParseOne(doc_point.root(), path, count == 1 || point != kAllSweepPoints);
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

void CheckScriptNames(const ReplayScript& script, const Simulation& sim) {
  if (!script.top) return;
  std::vector<std::string> robots, all_links;
  for (int r = 0; r < sim.numRobots(); ++r) {
    robots.push_back(sim.robot(r).desc.name);
    for (const Link& l : sim.robot(r).model.links) all_links.push_back(sim.robot(r).desc.name + "/" + l.name);
  }
  if (const JsonValue links = script.top.find("links")) {
    for (size_t i = 0; i < script.links.size() && i < links.size(); ++i) {
      const std::string& spec = script.links[i];
      std::string near = DidYouMean(spec, all_links);
      const size_t slash = spec.find('/');
      if (slash == std::string::npos)  // a link name alone: the robot that has it
        for (int r = 0; r < sim.numRobots() && near.empty(); ++r)
          if (sim.robot(r).model.linkIndex(spec) >= 0) near = "did you mean '" + sim.robot(r).desc.name + "/" + spec + "'?";
      const int r = slash == std::string::npos ? -1 : sim.findRobot(spec.substr(0, slash));
      if (r >= 0 && sim.robot(r).model.linkIndex(spec.substr(slash + 1)) >= 0) continue;
      std::string what;
      if (slash == std::string::npos) {
        what = "'" + spec + "' is not \"robot/link\"";
      } else if (r < 0) {
        what = "no robot '" + spec.substr(0, slash) + "' in the scene (robots: " + Join(robots) + ")";
      } else {
        what = "robot '" + spec.substr(0, slash) + "' has no link '" + spec.substr(slash + 1) + "'";
      }
      if (!near.empty()) {
        what += "; " + near;
      } else if (r >= 0) {
        std::vector<std::string> names;
        for (const Link& l : sim.robot(r).model.links) names.push_back(l.name);
        what += "; its links: " + Join(names);
      } else {
        what += "; write \"robot/link\", e.g. \"" + (all_links.empty() ? std::string("sawyer/tool_cloth") : all_links.back()) + "\"";
      }
      links[i].fail(what);
    }
  }
  if (const JsonValue pairs = script.top.find("contact_pairs")) {
    const World& world = sim.world();
    std::vector<std::string> groups;
    for (GroupId id = 0; id < world.groupCount(); ++id) groups.push_back(world.groupName(id));
    for (size_t i = 0; i < script.contact_pairs.size() && i < pairs.size(); ++i)
      for (const std::string& g : {script.contact_pairs[i].first, script.contact_pairs[i].second})
        if (world.groupId(g) < 0) {
          const std::string near = DidYouMean(g, groups);
          pairs[i].fail("unknown contact group '" + g + "'; " + (near.empty() ? "" : near + " ") +
                        "this scene has: " + Join(groups));
        }
  }
}

std::vector<ReplayScript> LoadReplayScript(const std::string& path, int point) {
  if (!IsFile(path))
    ThrowUserError(path, "", "script file not found; give the path of a replay script such as assets/scripts/joint_replay.json");
  return ParseReplayScript(ReadFile(path), path, point);
}

}  // namespace tb
