#include "engine/workflows/bed_bathing/report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace tb {

std::string MotionMetricsToJson(const std::vector<MotionMetrics>& motions) {
  nlohmann::json list = nlohmann::json::array();
  for (const MotionMetrics& m : motions)
    list.push_back({{"name", m.name},
                    {"mean_force_N", m.mean_force_N},
                    {"max_force_N", m.max_force_N},
                    {"mean_speed_cm_s", m.mean_speed_cm_s},
                    {"reward", m.reward},
                    {"cumulative_reward", m.cumulative_reward},
                    {"wiped_percent", m.wiped_percent},
                    {"zone_max_force_N", m.zone_max_force_N}});
  return nlohmann::json({{"motions", list}}).dump(2);
}

std::string FormatMotionMetricsTable(const std::vector<MotionMetrics>& motions) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %10s %10s %12s %9s %11s %9s %11s\n", "motion", "mean F[N]", "max F[N]",
                "speed[cm/s]", "reward", "cumulative", "wiped[%]", "zone F[N]");
  out << line;
  for (const MotionMetrics& m : motions) {
    std::snprintf(line, sizeof line, "%-14s %10.2f %10.2f %12.2f %9.2f %11.2f %9.1f %11.2f\n", m.name.c_str(),
                  m.mean_force_N, m.max_force_N, m.mean_speed_cm_s, m.reward, m.cumulative_reward, m.wiped_percent,
                  m.zone_max_force_N);
    out << line;
  }
  return out.str();
}

const std::vector<std::string>& BedBathingRewardColumns() {
  static const std::vector<std::string> c = {"t",        "reward",   "cumulative_reward", "distance",
                                             "action",   "wiping",   "velocity",          "force_nontarget",
                                             "high_forces", "new_markers", "motion"};
  return c;
}

const std::vector<std::string>& BedBathingRewardUnits() {
  static const std::vector<std::string> u = {"s", "", "", "", "", "", "", "", "", "", ""};
  return u;
}

void BedBathingRewardRow(const BedBathingTaskStep& ts, double* r) {
  const double v[kBedBathingRewardColumns] = {ts.t,           ts.terms.total,          ts.cumulative,
                                              ts.terms.distance, ts.terms.action,      ts.terms.wiping,
                                              ts.terms.velocity, ts.terms.force_nontarget, ts.terms.high_forces,
                                              double(ts.new_markers), double(ts.motion)};
  std::copy(v, v + kBedBathingRewardColumns, r);
}

const std::vector<std::string>& BedBathingSampleColumns() {
  static const std::vector<std::string> c = {"force_on_person", "tool_force_on_person", "contact", "speed", "motion",
                                             "offset_x", "offset_y", "offset_z", "lift", "commanded_x", "commanded_y",
                                             "commanded_z", "ik_error"};
  return c;
}

const std::vector<std::string>& BedBathingSampleUnits() {
  static const std::vector<std::string> u = {"N", "N", "", "m/s", "", "m", "m", "m", "m", "m", "m", "m", "m"};
  return u;
}

void BedBathingSampleRow(const BedBathingSample& s, double* row) {
  const double v[kBedBathingSampleColumns] = {s.force_N,     s.tool_force_N,  s.contact ? 1.0 : 0.0, s.speed_m_s,
                                              double(s.motion), s.offset.x(), s.offset.y(),  s.offset.z(),
                                              s.lift_m,    s.commanded.x(), s.commanded.y(), s.commanded.z(),
                                              s.ik_error_m};
  std::copy(v, v + kBedBathingSampleColumns, row);
}

void BedBathingEventText(const BedBathingEvent& e, const BedBathingPlan& plan, char* text, size_t size) {
  const char* name = e.motion >= 0 && e.motion < int(plan.size()) ? plan[size_t(e.motion)].name.c_str() : "?";
  std::snprintf(text, size, "%s%s", e.start ? "motion started: " : "motion finished: ", name);
}

}  // namespace tb
