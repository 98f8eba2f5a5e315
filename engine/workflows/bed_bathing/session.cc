#include "engine/workflows/bed_bathing/session.h"

#include <cmath>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {
namespace {

using json = nlohmann::json;

// Typed reads of one JSON object that refuse unknown keys.
class Reader {
 public:
  Reader(const json& j, std::string src, std::string place) : j_(j), src_(std::move(src)), place_(std::move(place)) {
    if (!j_.is_object()) ThrowUserError(src_, place_, "expected a JSON object");
  }
  std::string key(const char* k) const { return place_.empty() ? k : place_ + "." + k; }
  const json* get(const char* k) {
    seen_.insert(k);
    return j_.contains(k) ? &j_.at(k) : nullptr;
  }
  double number(const char* k, double def, double lo, double hi) {
    const json* v = get(k);
    if (!v) return def;
    if (!v->is_number()) ThrowUserError(src_, key(k), "expected a number");
    const double d = v->get<double>();
    if (!(d >= lo && d <= hi))
      ThrowUserError(src_, key(k), "must be in [" + json(lo).dump() + ", " + json(hi).dump() + "]");
    return d;
  }
  bool boolean(const char* k, bool def) {
    const json* v = get(k);
    if (!v) return def;
    if (!v->is_boolean()) ThrowUserError(src_, key(k), "expected true or false");
    return v->get<bool>();
  }
  std::string string(const char* k, const std::string& def) {
    const json* v = get(k);
    if (!v) return def;
    if (!v->is_string()) ThrowUserError(src_, key(k), "expected a string");
    return v->get<std::string>();
  }
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) ThrowUserError(src_, key(it.key().c_str()), "unknown key (check the spelling)");
  }

 private:
  const json& j_;
  std::string src_, place_;
  std::set<std::string> seen_;
};

}  // namespace

std::string BedBathingSessionToJson(const BedBathingSession& s) {
  const DmpLearnOptions& l = s.plan.dmp;
  json j;
  j["format"] = "teachbench-dmp-session";
  j["version"] = kBedBathingSessionVersion;
  j["scene"] = s.scene;
  j["demo"] = s.demo_path.empty() ? "bundled" : s.demo_path;
  j["learn"] = {{"K", l.K},
                {"D", l.D < 0 ? 2.0 * std::sqrt(l.K) : l.D},
                {"bases", l.bases},
                {"width", l.width_scale},
                {"forcing", forcingModeName(l.forcing)},
                {"orientation", orientationModeName(s.plan.orientation)},
                {"align_demo", s.plan.align_demo}};
  auto stroke = [](const WipeStroke& w) { return json{{"t0", w.t0}, {"t_elbow", w.t_elbow}, {"t1", w.t1}}; };
  j["strokes"] = {{"descending", stroke(s.descending)}, {"ascending", stroke(s.ascending)}};
  j["tau"] = s.plan.tau_scale;
  const ComplianceSettings& c = s.compliance;
  j["compliance"] = {{"retreat", c.retreat},
                     {"approach", c.approach},
                     {"force_limit_N", c.force_limit_N},
                     {"retreat_step_m", c.retreat_step_m},
                     {"approach_step_m", c.approach_step_m}};
  j["motions"] = json::parse(WipeMotionsToJson(s.motions));
  j["zones"] = json::parse(AvoidZonesToJson(s.zones)).at("zones");
  return j.dump(2) + "\n";
}

BedBathingSession BedBathingSessionFromJson(const std::string& text, const std::string& src,
                                            const std::string& base_dir) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    ThrowUserError(src, "", std::string("invalid JSON: ") + e.what());
  }
  Reader top(j, src, "");
  if (top.string("format", "") != "teachbench-dmp-session")
    ThrowUserError(src, "format", "expected \"teachbench-dmp-session\" (is this a DMP session file?)");
  const json* v = top.get("version");
  if (!v || !v->is_number_integer() || v->get<int>() < 1) ThrowUserError(src, "version", "expected a positive integer");
  if (v->get<int>() > kBedBathingSessionVersion)
    ThrowUserError(src, "version", "file version " + std::to_string(v->get<int>()) +
                                       " is newer than this program's (" + std::to_string(kBedBathingSessionVersion) +
                                       "); update teachbench");
  BedBathingSession s;
  auto resolve = [&](const std::string& path) {
    std::filesystem::path p(path);
    return p.is_relative() && !base_dir.empty() ? (std::filesystem::path(base_dir) / p).string() : path;
  };
  s.scene = top.string("scene", s.scene);
  if (s.scene.empty()) ThrowUserError(src, "scene", "expected a bundled scene name or a scene file");
  // a bundled name stays a name; anything with a folder or .json is a path
  if (s.scene.find('/') != std::string::npos || s.scene.find(".json") != std::string::npos) s.scene = resolve(s.scene);
  const std::string demo = top.string("demo", "bundled");
  if (demo.empty()) ThrowUserError(src, "demo", "expected \"bundled\" or a demonstration CSV path");
  if (demo != "bundled") s.demo_path = resolve(demo);
  if (const json* st = top.get("strokes")) {
    Reader r(*st, src, "strokes");
    for (const char* name : {"descending", "ascending"}) {
      const json* w = r.get(name);
      if (!w) ThrowUserError(src, std::string("strokes.") + name, "missing (t0, t_elbow, t1 in s)");
      Reader t(*w, src, std::string("strokes.") + name);
      WipeStroke k{t.number("t0", 0, 0, 1e6), t.number("t_elbow", 0, 0, 1e6), t.number("t1", 0, 0, 1e6)};
      t.finish();
      if (!(k.t0 < k.t_elbow && k.t_elbow < k.t1))
        ThrowUserError(src, std::string("strokes.") + name, "expected t0 < t_elbow < t1");
      (std::string(name) == "descending" ? s.descending : s.ascending) = k;
    }
    r.finish();
  } else if (!s.demo_path.empty()) {
    ThrowUserError(src, "strokes", "missing: a session with its own demo needs the demo's stroke times");
  }
  if (const json* l = top.get("learn")) {
    Reader r(*l, src, "learn");
    DmpLearnOptions& o = s.plan.dmp;
    o.K = r.number("K", o.K, 1e-6, 1e6);
    o.D = r.number("D", 2.0 * std::sqrt(o.K), 0.0, 1e6);
    const double bases = r.number("bases", o.bases, 1, 1000);
    if (bases != std::floor(bases)) ThrowUserError(src, "learn.bases", "expected a whole number");
    o.bases = int(bases);
    o.width_scale = r.number("width", o.width_scale, 1e-3, 100);
    o.forcing = ParseForcingMode(r.string("forcing", forcingModeName(o.forcing)), src, "learn.forcing");
    s.plan.orientation =
        ParseOrientationMode(r.string("orientation", orientationModeName(s.plan.orientation)), src, "learn.orientation");
    s.plan.align_demo = r.boolean("align_demo", s.plan.align_demo);
    r.finish();
  }
  s.plan.tau_scale = top.number("tau", s.plan.tau_scale, 1e-3, 100);
  if (!(s.plan.tau_scale > 0)) ThrowUserError(src, "tau", "must be positive");
  if (const json* c = top.get("compliance")) {
    Reader r(*c, src, "compliance");
    ComplianceSettings& o = s.compliance;
    o.retreat = r.boolean("retreat", o.retreat);
    o.approach = r.boolean("approach", o.approach);
    o.force_limit_N = r.number("force_limit_N", o.force_limit_N, 1e-3, 1e4);
    o.retreat_step_m = r.number("retreat_step_m", o.retreat_step_m, 0, 1);
    o.approach_step_m = r.number("approach_step_m", o.approach_step_m, 0, 1);
    r.finish();
  }
  const json* m = top.get("motions");
  if (!m) ThrowUserError(src, "motions", "missing; save the session from the DMP panel or copy a pairs file's motions");
  s.motions = WipeMotionsFromJson(m->dump(), src, "motions");
  if (const json* z = top.get("zones")) {
    if (!z->is_array()) ThrowUserError(src, "zones", "expected a list of zones");
    json wrapped = {{"format", "teachbench-avoid-zones"}, {"version", kAvoidZonesVersion}, {"zones", *z}};
    s.zones = AvoidZonesFromJson(wrapped.dump(), src);
  }
  top.finish();
  return s;
}

void SaveBedBathingSession(const std::string& path, const BedBathingSession& session) {
  WriteFileAtomic(path, BedBathingSessionToJson(session));
}

WipeDemo LoadSessionDemo(const BedBathingSession& s) {
  WipePairsFile strokes = LoadWipePairs(BundledWipePairsPath());
  if (s.demo_path.empty()) return LoadWipeDemo(BundledWipeDemoPath(), strokes);
  strokes.descending = s.descending;
  strokes.ascending = s.ascending;
  return LoadWipeDemo(s.demo_path, strokes);
}

BedBathingSession LoadBedBathingSession(const std::string& path) {
  return BedBathingSessionFromJson(ReadFile(path), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace tb
