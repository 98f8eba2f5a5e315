#include "engine/runner/sweep_summary.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<SweepRun> SweepRuns(const std::vector<ReplayScript>& runs) {
  std::vector<SweepRun> v;
  v.reserve(runs.size());
  for (const ReplayScript& s : runs) v.push_back({s.runName(), s.file, s.sweep_index});
  return v;
}

void CheckDistinctRunFolders(const std::vector<SweepRun>& plan, const std::string& out) {
  std::map<std::string, const SweepRun*> first;
  for (const SweepRun& r : plan) {
    const auto [it, added] = first.emplace(r.run, &r);
    if (added) continue;
    const std::string dir = (fs::path(out) / r.run).string();
    if (it->second->script == r.script)
      ThrowUserError(dir, "", r.script + " is given twice; give each script once");
    ThrowUserError(dir, "", "both " + it->second->script + " and " + r.script +
                                " would write this run folder; rename one of the scripts or give each its own --out");
  }
}

int SweepSummary::okCount() const {
  int n = 0;
  for (const SweepEntry& e : runs)
    if (e.has_result && e.result.status.ok() && !e.result.diverged) ++n;
  return n;
}

int SweepSummary::exitCode() const {
  int code = 0;
  for (const SweepEntry& e : runs) {
    if (e.has_result) {
      if (e.result.diverged || !e.result.status.ok()) code = std::max(code, 1);
    } else {
      code = std::max(code, e.exit_code == 2 ? 2 : 1);
    }
  }
  return code;
}

std::string SweepSummaryPath(const std::string& out) { return (fs::path(out) / "summary.json").string(); }

std::string SweepSummaryToJson(const SweepSummary& s) {
  json runs = json::array();
  for (const SweepEntry& e : s.runs) {
    json r;
    if (e.has_result) {
      r = json::parse(ReplayResultToJson(e.result));  // the run's summary.json, as it is
    } else {
      r["run"] = e.planned.run;
      r["script"] = e.planned.script;
      r["sweep_index"] = e.planned.sweep_index;
      r["status"] = "failed";
      r["error"] = e.error;
    }
    r["has_result"] = e.has_result;
    r["exit_code"] = e.exit_code;
    runs.push_back(std::move(r));
  }
  json j;
  j["format"] = "teachbench-sweep-summary";
  j["version"] = kSweepSummaryVersion;
  j["out"] = s.out;
  j["count"] = s.runs.size();
  j["ok"] = s.okCount();
  j["failed"] = int(s.runs.size()) - s.okCount();
  j["runs"] = std::move(runs);
  return j.dump(2) + "\n";
}

SweepSummary SweepSummaryFromJson(const std::string& text, const std::string& file) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) ThrowUserError(file, "", "not JSON; expected a teachbench sweep summary");
  if (!j.contains("format") || j["format"] != "teachbench-sweep-summary")
    ThrowUserError(file, "format", "expected \"teachbench-sweep-summary\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int64_t>() < 1)
    ThrowUserError(file, "version", "missing or not a positive integer");
  if (j["version"].get<int64_t>() > kSweepSummaryVersion)
    ThrowUserError(file, "version", "newer than this teachbench reads (" + std::to_string(kSweepSummaryVersion) +
                                        "); update teachbench");
  if (!j.contains("runs") || !j["runs"].is_array()) ThrowUserError(file, "runs", "missing or not an array");
  SweepSummary s;
  if (j.contains("out") && j["out"].is_string()) s.out = j["out"].get<std::string>();
  const json& runs = j["runs"];
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string place = "runs[" + std::to_string(i) + "]";
    const json& r = runs[i];
    try {
      SweepEntry e;
      e.planned.run = r.at("run").get<std::string>();
      e.planned.script = r.at("script").get<std::string>();
      e.planned.sweep_index = r.at("sweep_index").get<int>();
      e.has_result = r.at("has_result").get<bool>();
      e.exit_code = r.at("exit_code").get<int>();
      if (e.has_result) {
        e.result = ReplayResultFromJson(r.dump());
      } else {
        e.error = r.at("error").get<std::string>();
      }
      s.runs.push_back(std::move(e));
    } catch (const std::exception& ex) {
      ThrowUserError(file, place, std::string("not a sweep entry: ") + ex.what());
    }
  }
  return s;
}

void WriteSweepSummary(const SweepSummary& s) {
  std::error_code ec;
  fs::create_directories(s.out, ec);
  WriteFileAtomic(SweepSummaryPath(s.out), SweepSummaryToJson(s));
}

std::string FormatReplayTable(const SweepSummary& s) {
  size_t w = 3;
  for (const SweepEntry& e : s.runs)
    if (e.has_result) w = std::max(w, e.result.run.size());
  std::string out;
  char line[1024];
  std::snprintf(line, sizeof line, "%-*s  %10s  %8s  %8s  %14s  %s\n", int(w), "run", "duration_s", "steps", "RTF",
                "rms_err_rad", "output");
  out += line;
  for (const SweepEntry& e : s.runs) {
    if (!e.has_result) continue;
    const ReplayResult& r = e.result;
    const std::string note = r.status.ok() ? "" : "  (" + (r.diverged ? std::string("diverged") : r.status.text()) + ")";
    char rms[32];
    if (r.tracking_recorded)
      std::snprintf(rms, sizeof rms, "%14.3e", r.rms_tracking_error);
    else
      std::snprintf(rms, sizeof rms, "%14s", "not recorded");
    std::snprintf(line, sizeof line, "%-*s  %10.3f  %8lld  %8.2f  %s  ", int(w), r.run.c_str(), r.sim_time_s,
                  static_cast<long long>(r.steps), r.real_time_factor, rms);
    out += line;
    out += r.dir + note + "\n";
  }
  for (const SweepEntry& e : s.runs)
    if (!e.has_result)
      out += e.planned.run + ": failed (exit " + std::to_string(e.exit_code) + "): " + e.error + "\n";
  return out;
}

}  // namespace tb
