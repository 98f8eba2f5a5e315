#include "engine/runner/slurm.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// #SBATCH lines are split by sbatch without shell quoting: keep them plain.
void CheckPlain(const std::string& option, const std::string& value) {
  for (char c : value)
    if (std::isspace(static_cast<unsigned char>(c)) || c == '\'' || c == '"' || c == '\\' || c == '%')
      ThrowUserError(option, "",
                     "'" + value + "' holds whitespace, a quote, a backslash or '%', which #SBATCH lines cannot hold; "
                     "choose a plain path");
}

std::string AbsOut(const SlurmOptions& o) {
  fs::path p(o.out);
  return (p.is_absolute() ? p : fs::path(o.workdir) / p).lexically_normal().string();
}

std::string JobName(const SlurmOptions& o, const std::vector<SweepRun>& runs) {
  if (!o.job_name.empty()) return o.job_name;
  std::string n = runs.empty() ? "sweep" : fs::path(runs[0].script).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return "tb-" + n;
}

// The #SBATCH lines both scripts share.
std::string CommonLines(const SlurmOptions& o) {
  std::string s;
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=1\n";
  s += "#SBATCH --chdir=" + o.workdir + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  return s;
}

std::string LastLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    // the progress bar's carriage returns: keep what follows the last one
    size_t cr = line.rfind('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  return last;
}

bool ReadWhole(const fs::path& p, std::string& text) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return false;
  try {
    text = ReadFile(p.string());
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

void CheckSlurmOptions(const SlurmOptions& o) {
  static const std::regex kPartition("[A-Za-z0-9_.,-]+");
  static const std::regex kTime("([0-9]+-[0-9]+(:[0-9]+){0,2})|([0-9]+(:[0-9]+){0,2})|UNLIMITED|INFINITE|unlimited|infinite");
  if (!o.partition.empty() && !std::regex_match(o.partition, kPartition))
    ThrowUserError("--partition", "", "'" + o.partition + "' is not a partition name (letters, digits, _ . - and ,)");
  if (!o.time.empty() && !std::regex_match(o.time, kTime))
    ThrowUserError("--time", "",
                   "'" + o.time + "' is not a Slurm time; use minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS");
  if (o.max_running < 0) ThrowUserError("--jobs", "", "must be >= 1");
  CheckPlain("--out", o.out);
  CheckPlain("the working folder", o.workdir);
  if (!o.job_name.empty()) CheckPlain("the job name", o.job_name);
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

std::string SlurmDir(const std::string& out) { return (fs::path(out) / "slurm").string(); }

std::string SweepPlanToJson(const std::vector<SweepRun>& runs) {
  json list = json::array();
  for (const SweepRun& r : runs) list.push_back({{"run", r.run}, {"script", r.script}, {"sweep_index", r.sweep_index}});
  json j;
  j["format"] = "teachbench-sweep-plan";
  j["version"] = kSweepPlanVersion;
  j["runs"] = std::move(list);
  return j.dump(2) + "\n";
}

std::vector<SweepRun> SweepPlanFromJson(const std::string& text, const std::string& file) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("format") || j["format"] != "teachbench-sweep-plan")
    ThrowUserError(file, "", "not a teachbench sweep plan (written by replay --slurm)");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int64_t>() < 1 ||
      j["version"].get<int64_t>() > kSweepPlanVersion)
    ThrowUserError(file, "version", "expected " + std::to_string(kSweepPlanVersion));
  if (!j.contains("runs") || !j["runs"].is_array()) ThrowUserError(file, "runs", "missing or not an array");
  std::vector<SweepRun> runs;
  for (size_t i = 0; i < j["runs"].size(); ++i) {
    const json& r = j["runs"][i];
    try {
      runs.push_back({r.at("run").get<std::string>(), r.at("script").get<std::string>(), r.at("sweep_index").get<int>()});
    } catch (const json::exception&) {
      ThrowUserError(file, "runs[" + std::to_string(i) + "]", "expected {\"run\", \"script\", \"sweep_index\"}");
    }
  }
  return runs;
}

std::string SlurmArrayScript(const std::vector<SweepRun>& runs, const SlurmOptions& o) {
  if (runs.empty()) throw std::invalid_argument("SlurmArrayScript: no runs");
  const std::string logs = (fs::path(SlurmDir(AbsOut(o))) / "logs").string();
  std::string s = "#!/bin/bash\n";
  s += "# teachbench sweep: one array task per run (written by `teachbench replay --slurm`).\n";
  s += "# Again by hand: sbatch " + SlurmDir(AbsOut(o)) + "/replay.sbatch, then\n";
  s += "#   sbatch --dependency=afterany:JOBID " + SlurmDir(AbsOut(o)) + "/collect.sbatch\n";
  s += "#SBATCH --job-name=" + JobName(o, runs) + "\n";
  s += "#SBATCH --array=0-" + std::to_string(runs.size() - 1);
  if (o.max_running > 0) s += "%" + std::to_string(o.max_running);
  s += "\n";
  s += CommonLines(o);
  s += "#SBATCH --output=" + logs + "/task-%a.out\n";
  std::string extra;
  for (const std::string& a : o.extra_args) extra += " " + ShellQuote(a);

  bool one_script = true;
  for (size_t i = 0; i < runs.size(); ++i)
    if (runs[i].script != runs[0].script || runs[i].sweep_index != int(i)) one_script = false;
  s += "i=\"$SLURM_ARRAY_TASK_ID\"\n";
  if (one_script) {
    s += ShellQuote(o.exe) + " replay-one " + ShellQuote(runs[0].script) + " --index \"$i\" --out " +
         ShellQuote(o.out) + " --quiet" + extra + "\n";
  } else {
    s += "scripts=(";
    for (size_t i = 0; i < runs.size(); ++i) s += (i ? " " : "") + ShellQuote(runs[i].script);
    s += ")\nindices=(";
    for (size_t i = 0; i < runs.size(); ++i) s += (i ? " " : "") + std::to_string(runs[i].sweep_index);
    s += ")\n";
    s += ShellQuote(o.exe) + " replay-one \"${scripts[$i]}\" --index \"${indices[$i]}\" --out " + ShellQuote(o.out) +
         " --quiet" + extra + "\n";
  }
  s += "code=$?\n";
  s += "echo \"$code\" > " + ShellQuote(logs + "/task-") + "\"$i\"" + ShellQuote(".exit") + "\n";
  s += "exit \"$code\"\n";
  return s;
}

std::string SlurmCollectScript(const std::vector<SweepRun>& runs, const SlurmOptions& o) {
  std::string s = "#!/bin/bash\n";
  s += "# teachbench sweep: gathers the runs' summaries into OUT/summary.json after the array ends.\n";
  s += "#SBATCH --job-name=" + JobName(o, runs) + "-collect\n";
  s += CommonLines(o);
  s += "#SBATCH --output=" + SlurmDir(AbsOut(o)) + "/collect.out\n";
  s += "exec " + ShellQuote(o.exe) + " replay-collect " + ShellQuote(o.out) + "\n";
  return s;
}

std::string ParseSbatchJobId(const std::string& text) {
  std::string t = text;
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  size_t nl = t.rfind('\n');
  if (nl != std::string::npos) t = t.substr(nl + 1);  // warnings may come first
  t = t.substr(0, t.find(';'));
  if (t.empty() || !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
    throw std::runtime_error("sbatch printed no job id: '" + text + "'");
  return t;
}

SweepSummary CollectSweep(const std::string& out) {
  std::error_code ec;
  if (!fs::is_directory(out, ec)) ThrowUserError(out, "", "not a folder; give the --out folder of a sweep");
  SweepSummary s;
  s.out = out;
  const fs::path slurm = SlurmDir(out);
  std::vector<SweepRun> plan;
  std::string text;
  const bool planned = ReadWhole(slurm / "runs.json", text);
  if (planned) {
    plan = SweepPlanFromJson(text, (slurm / "runs.json").string());
  } else {
    // no plan: every run folder with a replay summary
    std::vector<std::pair<SweepRun, std::string>> found;
    for (const fs::directory_entry& d : fs::directory_iterator(out, ec)) {
      std::string t;
      if (!d.is_directory() || !ReadWhole(d.path() / "summary.json", t)) continue;
      try {
        ReplayResult r = ReplayResultFromJson(t);
        if (r.run != d.path().filename().string()) continue;
        found.push_back({{r.run, r.script, r.sweep_index}, r.script});
      } catch (const std::exception&) {
      }
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
      return a.second != b.second ? a.second < b.second : a.first.sweep_index < b.first.sweep_index;
    });
    for (auto& f : found) plan.push_back(f.first);
  }
  if (plan.empty())
    ThrowUserError(out, "", "holds no replay runs (no slurm/runs.json and no RUN/summary.json); give a sweep's --out");

  for (size_t i = 0; i < plan.size(); ++i) {
    SweepEntry e;
    e.planned = plan[i];
    const fs::path log = slurm / "logs" / ("task-" + std::to_string(i) + ".out");
    const fs::path exit_file = slurm / "logs" / ("task-" + std::to_string(i) + ".exit");
    std::string t;
    bool have_exit = false;
    e.exit_code = -1;
    if (planned && ReadWhole(exit_file, t)) {
      try {
        e.exit_code = std::stoi(t);
        have_exit = true;
      } catch (const std::exception&) {
      }
    }
    const fs::path summary = fs::path(out) / e.planned.run / "summary.json";
    if (ReadWhole(summary, t)) {
      try {
        e.result = ReplayResultFromJson(t);
        e.has_result = e.result.run == e.planned.run;
      } catch (const std::exception&) {
      }
    }
    if (e.has_result) {
      if (!have_exit) e.exit_code = e.result.status.ok() && !e.result.diverged ? 0 : 1;
    } else if (ReadWhole(log, t) && !LastLine(t).empty()) {
      e.error = LastLine(t);
      if (!have_exit) e.error += " (the task ended without an exit status: killed or out of time?)";
    } else {
      e.error = planned ? "no summary.json and no log " + log.string() + " (the array task did not run)"
                        : "no summary.json in " + (fs::path(out) / e.planned.run).string();
    }
    s.runs.push_back(std::move(e));
  }
  return s;
}

}  // namespace tb
