// The teaching journal: an append-only log of what the teacher did in a
// teaching session (confirmed, skipped and undone frames, updates on demand,
// finished updates), one record per line, each written and fsync'ed before
// append() returns, so a killed program loses nothing it had confirmed.
//
//   # teachbench teaching journal, version 1
//   cbf43926 {"seq":1,"op":"confirm","frame":0,"x_gt":[...],...}
//
// A line is the CRC-32 (IEEE 802.3, written here; 8 lowercase hex digits) of
// the JSON text after the space, then that text. Reading drops a torn last
// record (a line without its newline, or a last line whose checksum or JSON
// does not hold: the write a kill cut short) and reports it; any other
// damage is a UserError "PATH/journal.tbj: line N: ...".
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/core/crc32.h"  // the records carry a CRC-32

namespace tb {

// 2: the "cancel_update" record (a policy update the teacher cancelled); 1 is read too.
inline constexpr int kTeachJournalVersion = 2;
inline constexpr const char* kTeachJournalFile = "journal.tbj";


struct TeachRecord {
  enum class Op { kConfirm, kSkip, kUndo, kUpdateNow, kUpdate, kCancelUpdate };
  Op op = Op::kConfirm;
  long seq = 0;     // 1, 2, ... in file order (set by append)
  int frame = -1;   // kept-frame index in the session's clip (confirm, skip, undo)
  // confirm: the teacher's pose (10 joints, rad), the policy's prediction on
  // show when it was confirmed, L_p2 of x_gt and L_p3 of the prediction
  Eigen::VectorXd x_gt, prediction;
  double L_p2 = 0.0, L_p3 = 0.0;
  std::string reason;    // skip
  // update: its number (1, 2, ...), the taught frames it had seen, its
  // policy snapshot (relative to the session folder) and the plot's numbers;
  // cancel_update: the number of the update the teacher cancelled (it and
  // the closed batches after it were dropped, their frames waiting again)
  int update = 0;
  long taught = 0;
  std::string snapshot;
  double eval_L_p2 = 0.0, taught_L_p3 = 0.0;
};

const char* TeachOpName(TeachRecord::Op op);
// One record's JSON text (no newline). Doubles are written with 17
// significant digits, so they read back bit for bit.
std::string TeachRecordJson(const TeachRecord& r);

// A journal's text read as TeachJournal reads its file: the records, the torn
// last record's description ("" when none) and where the good records end.
// UserError "NAME: line N: ..." for a wrong header or damage before the end.
struct TeachJournalText {
  std::vector<TeachRecord> records;
  std::string torn;
  size_t good_end = 0;
};
TeachJournalText ParseTeachJournal(const std::string& data, const std::string& name);

// The journal file of a session folder, open for appending.
class TeachJournal {
 public:
  // Reads `path` (creating it with its header when missing and `writable`).
  // A torn last record is dropped (and cut from the file when `writable`, so
  // appends continue on a clean line); torn() then describes it.
  TeachJournal(const std::string& path, bool writable);
  ~TeachJournal();
  TeachJournal(const TeachJournal&) = delete;
  TeachJournal& operator=(const TeachJournal&) = delete;

  // Writes the record (seq set to the next number) and fsyncs the file before
  // returning. UserError naming the file when the write fails.
  void append(TeachRecord& record);

  const std::vector<TeachRecord>& records() const { return records_; }
  // "" or "PATH: line N: torn last record dropped (...)".
  const std::string& torn() const { return torn_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<TeachRecord> records_;
  std::string torn_;
};

}  // namespace tb
