// What a recording holds: its description (scene, seed, rates) and the list of
// streams with named, unit-carrying columns. Shared by the writer, the reader
// and the exporters.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tb {

// Format name and version written into every meta.json.
inline constexpr const char* kRecordingFormat = "teachbench-recording";
inline constexpr int kRecordingVersion = 1;
// Name and file of the one event stream of (time, text) markers.
inline constexpr const char* kMarkersStreamName = "markers";
inline constexpr const char* kMarkersFileName = "markers.jsonl";

// What a stream holds; the exporters use it to build robomimic's states,
// actions and rewards. Written to meta.json as the snake_case name.
enum class StreamKind {
  kTime,             // "time": simulation time [s], usually one column "t"
  kJointPositions,   // "joint_positions": one column per joint [rad or m]
  kJointVelocities,  // "joint_velocities": [rad/s or m/s]
  kJointTargets,     // "joint_targets": servo set points [rad or m]
  kLinkPoses,        // "link_poses": per link x y z qw qx qy qz [m, -]
  kContactForces,    // "contact_forces": per group pair fx fy fz [N] ...
  kReward,           // "reward": scalar reward per sample
  kMarkers,          // "markers": (t, text) events, see RecordingWriter::mark
  kCustom,           // "custom": any workflow-specific stream
};

// "joint_positions" for kJointPositions, and so on.
const char* StreamKindName(StreamKind kind);
// Inverse of StreamKindName; returns false for an unknown name.
bool ParseStreamKind(const std::string& name, StreamKind* kind);

// One stream: a table of float64 rows (or, for kMarkers, text events).
struct StreamInfo {
  std::string name;                  // [A-Za-z0-9_.-]+, unique; also the file stem
  StreamKind kind = StreamKind::kCustom;
  std::vector<std::string> columns;  // one name per column
  std::vector<std::string> units;    // one unit per column ("rad", "N", "" if none)
  double rate_hz = 0;                // sample rate; 0 = irregular ("event" in meta.json)
  std::string file;                  // data file inside the recording folder
  int64_t rows = 0;                  // rows (or markers) stored; reader: rows read
};

// A marker of an event, e.g. "frame confirmed" at t = 12.5 s.
struct Marker {
  double t = 0;  // [s] simulation time
  std::string text;
};

// The description of a recording written to meta.json.
struct RecordingInfo {
  std::string scene;                         // scene file or name
  uint64_t seed = 0;                         // random seed of the run
  std::map<std::string, double> rates_hz;    // e.g. {"physics": 1000, "record": 100}
  std::map<std::string, std::string> attributes;  // free workflow-specific metadata
  std::string program_version;               // set by the writer (tb::ProgramVersion())
  std::string created;                       // set by the writer, UTC "2024-05-01T12:00:00Z"
};

}  // namespace tb
