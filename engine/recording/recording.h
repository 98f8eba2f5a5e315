// Reads a recording folder written by RecordingWriter (or by a process that
// was killed while writing one): the description, every stream as a row-major
// matrix, and the markers. Damage is either repaired and reported (a cut-off
// last row) or refused with a one-line UserError naming the file.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/recording/recording_types.h"

namespace tb {

// One stream's samples: rows x columns, row-major like the .bin file.
using StreamData = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Recording {
 public:
  // Loads everything into memory. Throws UserError "DIR/meta.json: key
  // 'streams[2].columns': expected array, got string" for broken metadata, and
  // "DIR/q.bin: header: ..." for a bad magic, a newer version or a column count
  // that does not match meta.json. A last row or marker line cut short by a
  // crash is dropped and reported by truncated() instead.
  static Recording Open(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const RecordingInfo& info() const { return info_; }
  // False when the writer never reached close() (killed, crashed, still running).
  bool isComplete() const { return complete_; }
  // True when a file ended in a partial row or line (dropped) or holds fewer
  // rows than a complete recording's meta.json says.
  bool truncated() const { return !truncation_.empty(); }
  // One line per damaged file, joined by "; "; empty when !truncated().
  std::string truncationMessage() const;

  // Numeric streams in declaration order (the marker stream is not among them).
  int streamCount() const { return static_cast<int>(streams_.size()); }
  const StreamInfo& stream(int i) const { return streams_.at(i); }
  int findStream(const std::string& name) const;  // -1 if none
  const StreamData& data(int i) const { return data_.at(i); }
  // Throws UserError "DIR: no stream 'NAME' (streams: a, b, c)" when missing.
  const StreamData& data(const std::string& name) const;
  const std::vector<Marker>& markers() const { return markers_; }
  // meta.json exactly as stored (the JSON exporter embeds it).
  const std::string& metaText() const { return meta_text_; }

 private:
  std::string dir_;
  RecordingInfo info_;
  bool complete_ = false;
  std::vector<std::string> truncation_;
  std::vector<StreamInfo> streams_;
  std::vector<StreamData> data_;
  std::vector<Marker> markers_;
  std::string meta_text_;
};

}  // namespace tb
