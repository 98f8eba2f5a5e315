#include "engine/workflows/bed_bathing/session.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"

namespace tb {
namespace {

using json = nlohmann::json;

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
  j["physics"] = bedBathingPhysicsName(s.physics);
  if (s.stepper != Stepper::kAuto) j["stepper"] = StepperName(s.stepper);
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
  const JsonValue top = JsonDocument::Parse(text, src).root();
  CheckFormatVersion(top, "teachbench-dmp-session", kBedBathingSessionVersion);
  BedBathingSession s;
  auto resolve = [&](const std::string& path) {
    std::filesystem::path p(path);
    return p.is_relative() && !base_dir.empty() ? (std::filesystem::path(base_dir) / p).string() : path;
  };
  s.scene = top.string("scene", s.scene);
  if (s.scene.empty()) top.fail("scene", "expected a bundled scene name or a scene file");
  // a bundled name stays a name; anything with a folder or .json is a path
  if (s.scene.find('/') != std::string::npos || s.scene.find(".json") != std::string::npos) s.scene = resolve(s.scene);
  const std::string demo = top.string("demo", "bundled");
  if (demo.empty()) top.fail("demo", "expected \"bundled\" or a demonstration CSV path");
  if (demo != "bundled") s.demo_path = resolve(demo);
  if (JsonValue st = top.find("strokes")) {
    for (const char* name : {"descending", "ascending"}) {
      const JsonValue t = st.find(name);
      if (!t) st.fail(name, "missing (t0, t_elbow, t1 in s)");
      WipeStroke k{t.number("t0", 0, 0, 1e6), t.number("t_elbow", 0, 0, 1e6), t.number("t1", 0, 0, 1e6)};
      t.finish();
      if (!(k.t0 < k.t_elbow && k.t_elbow < k.t1)) t.fail("expected t0 < t_elbow < t1");
      (std::string(name) == "descending" ? s.descending : s.ascending) = k;
    }
    st.finish();
  } else if (!s.demo_path.empty()) {
    top.fail("strokes", "missing: a session with its own demo needs the demo's stroke times");
  }
  if (JsonValue l = top.find("learn")) {
    DmpLearnOptions& o = s.plan.dmp;
    o.K = l.number("K", o.K, 1e-6, 1e6);
    o.D = l.number("D", 2.0 * std::sqrt(o.K), 0.0, 1e6);
    o.bases = int(l.integer("bases", o.bases, 1, 1000));
    o.width_scale = l.number("width", o.width_scale, 1e-3, 100);
    o.forcing = ParseForcingMode(l.string("forcing", forcingModeName(o.forcing)), src, l.place("forcing"));
    s.plan.orientation = ParseOrientationMode(l.string("orientation", orientationModeName(s.plan.orientation)), src,
                                              l.place("orientation"));
    s.plan.align_demo = l.boolean("align_demo", s.plan.align_demo);
    l.finish();
  }
  s.plan.tau_scale = top.number("tau", s.plan.tau_scale, 1e-3, 100);
  s.physics = ParseBedBathingPhysics(top.string("physics", "full"), src, top.place("physics"));
  try {
    s.stepper = ParseStepper(top.string("stepper", "auto"));
  } catch (const std::invalid_argument& e) {
    ThrowUserError(src, top.place("stepper"), e.what());
  }
  if (JsonValue c = top.find("compliance")) {
    ComplianceSettings& o = s.compliance;
    o.retreat = c.boolean("retreat", o.retreat);
    o.approach = c.boolean("approach", o.approach);
    o.force_limit_N = c.number("force_limit_N", o.force_limit_N, 1e-3, 1e4);
    o.retreat_step_m = c.number("retreat_step_m", o.retreat_step_m, 0, 1);
    o.approach_step_m = c.number("approach_step_m", o.approach_step_m, 0, 1);
    c.finish();
  }
  const JsonValue m = top.find("motions");
  if (!m) top.fail("motions", "missing; save the session from the DMP panel or copy a pairs file's motions");
  s.motions = WipeMotionsFromJson(m);
  if (JsonValue z = top.find("zones")) {
    if (!z.isArray()) z.fail("expected a list of zones");
    s.zones = AvoidZonesFromJson(z);
  }
  top.finishAll();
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
