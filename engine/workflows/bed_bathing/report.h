// How bed-bathing results are written out: the metrics as JSON and as a text
// table (the thesis's Tables 4-6 columns), the reward stream's columns and
// rows, and the motion markers' text. Shared by the task (recordings,
// summary.json), the CLI and the DMP panel.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engine/workflows/bed_bathing/executor.h"

namespace tb {

// {"motions": [{"name", "mean_force_N", "max_force_N", "mean_speed_cm_s", "reward",
// "cumulative_reward", "wiped_percent", "zone_max_force_N"}, ...]}
std::string MotionMetricsToJson(const std::vector<MotionMetrics>& motions);
// A fixed-width text table, one row per motion (plus a header).
std::string FormatMotionMetricsTable(const std::vector<MotionMetrics>& motions);

// The reward stream (one row per 0.1 s task step): 11 columns (t, reward,
// cumulative_reward, the six reward terms, new_markers, motion) and units.
inline constexpr int kBedBathingRewardColumns = 11;
const std::vector<std::string>& BedBathingRewardColumns();
const std::vector<std::string>& BedBathingRewardUnits();
void BedBathingRewardRow(const BedBathingTaskStep& step, double* row);  // no allocation

// The per-step "bed_bathing" stream: the last control sample (force, speed,
// compliance state), 13 columns.
inline constexpr int kBedBathingSampleColumns = 13;
const std::vector<std::string>& BedBathingSampleColumns();
const std::vector<std::string>& BedBathingSampleUnits();
void BedBathingSampleRow(const BedBathingSample& sample, double* row);  // no allocation

// "motion started: NAME" / "motion finished: NAME" into `text` (no allocation).
void BedBathingEventText(const BedBathingEvent& event, const BedBathingPlan& plan, char* text, size_t size);

}  // namespace tb
