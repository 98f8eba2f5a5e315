// Exports recordings to formats that Python tools read: CSV (one file per
// stream), HDF5 in the robomimic layout (one demo per recording) and JSON.
// Backs `teachbench export RECORDING... --format csv|hdf5|json --out PATH`.
//
// CSV (PATH is a folder): PATH/<stream>.csv per numeric stream, PATH/markers.csv
//   and a copy of PATH/meta.json; with several recordings PATH/<folder name>/...
//   (a repeated folder name gets "_2", "_3"). Header row: one cell per column,
//   "name [unit]", or just "name" when the unit is empty; markers.csv has
//   "t [s],text". Every file starts with the time, so pandas.read_csv(f).plot(x=0)
//   works on any one of them: a stream whose column 0 is already its time
//   (kind time, or column "t") is written as it is; any other gets a leading
//   "t [s]" column holding its rows' times, on AlignStream's assumptions: at
//   the reference's rate (or with a rate unknown), row k has reference sample
//   k's time (past the reference's end, extrapolated at its rate); at another
//   known rate, the reference's first time + k / rate_hz; with no times
//   recorded at all, k / rate_hz (NaN for an event stream).
//   Numbers are the shortest text that reads back bitwise equal
//   ("nan", "inf", "-inf" for non-finite values); cells with , " or newlines
//   are quoted as in RFC 4180. Rows are the stream's own samples (not aligned).
//
// HDF5 (PATH is a file; robomimic layout):
//   /                    attrs format = "teachbench-hdf5", version = 1
//   /data                attrs total (int64, sum of num_samples), env_args (JSON text:
//                        {"env_name": scene, "type": "teachbench", "env_kwargs": {"scene",
//                        "seed", "rates_hz", "stream_rates_hz", "program_version",
//                        "states_layout", "state_columns", "action_columns"}}, taken
//                        from the first recording)
//   /data/demo_N         N = 0, 1, ... in the order given; attrs num_samples (int64),
//                        source (folder), complete (uint8), states_columns, actions_columns
//                        (string arrays "stream/column"), actions_source, rewards_source
//     states   float64 (num_samples, S): the joint_positions streams then the
//              joint_velocities streams, each in declaration order, columns side by side
//     actions  float64 (num_samples, A): the joint_targets streams side by side; with
//              none, zeros of (num_samples, total joint_positions columns)
//     rewards  float64 (num_samples,): the first reward stream's column "reward" (else its
//              column 0), else a stream named "reward"; with none, zeros
//     dones    int64 (num_samples,): 0, and 1 at the last sample
//     obs/<stream>   float64 (num_samples, columns) for every numeric stream, aligned;
//                    attrs columns, units (string arrays), kind, rate_hz (0 = event)
//     markers/t float64 (M,), markers/text strings (M,): the event markers, not aligned
//   Alignment (see AlignStream): sample i of a demo is row i of the reference stream.
//
// JSON (PATH is a file): {"format": "teachbench-export-json", "version": 1,
//   "recordings": [{"source", "complete", "truncated", "meta": <meta.json>,
//   "streams": [{"name", "kind", "columns", "units", "rate_hz", "data": [[row], ...]}],
//   "markers": [{"t", "text"}]}]}; non-finite numbers become null. Meant for small
//   recordings (everything is built in memory).
//
// Every output is written beside PATH under a temporary name and renamed into
// place at the end, so a failed export never leaves a partial PATH.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/recording/recording.h"

namespace tb {

enum class ExportFormat { kCsv, kHdf5, kJson };

// "csv", "hdf5" (also "h5"), "json"; throws UserError "--format: unknown
// format 'x'; use csv, hdf5 or json" otherwise.
ExportFormat ParseExportFormat(const std::string& name);
const char* ExportFormatName(ExportFormat format);

struct ExportOptions {
  // Export incomplete (writer killed) or truncated recordings too; without it
  // they are refused with a UserError that names the recording and the fix.
  bool allow_partial = false;
  // Replace an existing PATH; without it an existing PATH is a UserError.
  bool overwrite = false;
};

// Opens every recording (all are checked before anything is written), then
// exports them into `out`. Throws UserError naming the file and what to do.
void ExportRecordings(const std::vector<std::string>& dirs, ExportFormat format,
                      const std::string& out, const ExportOptions& options = {});
// Same for recordings already open.
void ExportRecordings(const std::vector<const Recording*>& recordings, ExportFormat format,
                      const std::string& out, const ExportOptions& options = {});

// The stream every other is aligned to: the first stream of kind time, else
// the first numeric stream; -1 when the recording has no numeric stream.
int ReferenceStream(const Recording& rec);
// True when a stream's column 0 is its own time (kind time, or a column "t").
bool StartsWithTime(const StreamInfo& stream);
// Time [s] of each row of `stream`, as the CSV export's leading "t [s]" column
// gives it (see the CSV format above; NaN where nothing gives a time). The
// Python API's Recording.stream returns these beside the values.
Eigen::VectorXd StreamRowTimes(const Recording& rec, int stream);

// Samples of an aligned demo: the reference stream's rows, lowered to the
// row count of any stream with the same rate (a killed writer leaves streams
// a few rows apart), so no sample is made up.
int64_t AlignedSampleCount(const Recording& rec);

// Stream `stream` resampled onto the first `samples` reference samples, row i:
//  - a stream with the reference's rate: its row i;
//  - else, a stream whose column 0 is "t" when the reference has times (kind
//    time, or column 0 "t"): its last row with t <= t_i + 1e-9 s (nearest
//    previous time; before its first row, its first row);
//  - else, with both rates known: row floor(i * rate / reference rate);
//  - else row i. Indices past the end hold the last row; an empty stream
//    gives NaN.
StreamData AlignStream(const Recording& rec, int stream, int64_t samples);

}  // namespace tb
