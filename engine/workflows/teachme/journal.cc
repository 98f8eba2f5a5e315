#include "engine/workflows/teachme/journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/skeleton/nao_arm.h"

namespace tb {

using nlohmann::json;

namespace {

constexpr const char* kHeaderPrefix = "# teachbench teaching journal, version ";

json VectorJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Writes all of `data` (retrying short writes) and fsyncs.
bool WriteAllAndSync(int fd, const std::string& data) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += size_t(n);
  }
  return ::fsync(fd) == 0;
}

// Parses one record; throws std::runtime_error with what is wrong.
TeachRecord ParseRecord(const std::string& text) {
  const json j = json::parse(text);  // throws on broken JSON
  if (!j.is_object()) throw std::runtime_error("expected a JSON object");
  TeachRecord r;
  const std::string op = j.at("op").get<std::string>();
  if (op == "confirm") r.op = TeachRecord::Op::kConfirm;
  else if (op == "skip") r.op = TeachRecord::Op::kSkip;
  else if (op == "undo") r.op = TeachRecord::Op::kUndo;
  else if (op == "update_now") r.op = TeachRecord::Op::kUpdateNow;
  else if (op == "update") r.op = TeachRecord::Op::kUpdate;
  else if (op == "cancel_update") r.op = TeachRecord::Op::kCancelUpdate;
  else throw std::runtime_error("unknown op \"" + op + "\"");
  // whole numbers only: get<int>() of 1e300 would be undefined behaviour
  auto whole = [&](const char* key, long lo, long hi) -> long {
    const json& v = j.at(key);
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(hi)) ||
        (!v.is_number_unsigned() && (v.get<long>() < lo || v.get<long>() > hi)))
      throw std::runtime_error(std::string(key) + ": expected a whole number in " + std::to_string(lo) + ".." +
                               std::to_string(hi));
    return v.get<long>();
  };
  constexpr long kMaxInt = std::numeric_limits<int>::max();
  r.seq = whole("seq", 0, std::numeric_limits<long>::max());
  auto vec = [&](const char* key) {
    const json& a = j.at(key);
    if (!a.is_array() || a.size() != size_t(kNaoArmJointCount))
      throw std::runtime_error(std::string(key) + ": expected 10 numbers");
    Eigen::VectorXd v(kNaoArmJointCount);
    for (int i = 0; i < kNaoArmJointCount; ++i) {
      v[i] = a[size_t(i)].get<double>();
      if (!std::isfinite(v[i])) throw std::runtime_error(std::string(key) + ": not a finite number");
    }
    return v;
  };
  switch (r.op) {
    case TeachRecord::Op::kConfirm:
      r.frame = int(whole("frame", -1, kMaxInt));
      r.x_gt = vec("x_gt");
      r.prediction = vec("prediction");
      r.L_p2 = j.at("L_p2").get<double>();
      r.L_p3 = j.at("L_p3").get<double>();
      break;
    case TeachRecord::Op::kSkip:
      r.frame = int(whole("frame", -1, kMaxInt));
      r.reason = j.value("reason", "");
      break;
    case TeachRecord::Op::kUndo:
      r.frame = int(whole("frame", -1, kMaxInt));
      break;
    case TeachRecord::Op::kUpdateNow:
      break;
    case TeachRecord::Op::kCancelUpdate:
      r.update = int(whole("update", 1, kMaxInt));
      break;
    case TeachRecord::Op::kUpdate:
      r.update = int(whole("update", 0, kMaxInt));
      r.taught = whole("taught", 0, std::numeric_limits<long>::max());
      r.snapshot = j.value("snapshot", "");
      r.eval_L_p2 = j.value("eval_L_p2", 0.0);
      r.taught_L_p3 = j.value("taught_L_p3", 0.0);
      break;
  }
  const bool framed = r.op == TeachRecord::Op::kConfirm || r.op == TeachRecord::Op::kSkip || r.op == TeachRecord::Op::kUndo;
  if (r.frame < -1 || (framed && r.frame < 0))
    throw std::runtime_error("frame: expected a frame index >= 0");
  return r;
}

}  // namespace

const char* TeachOpName(TeachRecord::Op op) {
  switch (op) {
    case TeachRecord::Op::kConfirm: return "confirm";
    case TeachRecord::Op::kSkip: return "skip";
    case TeachRecord::Op::kUndo: return "undo";
    case TeachRecord::Op::kUpdateNow: return "update_now";
    case TeachRecord::Op::kUpdate: return "update";
    case TeachRecord::Op::kCancelUpdate: return "cancel_update";
  }
  return "?";
}

std::string TeachRecordJson(const TeachRecord& r) {
  // nlohmann writes doubles in the shortest form that reads back exactly
  json j;
  j["seq"] = r.seq;
  j["op"] = TeachOpName(r.op);
  switch (r.op) {
    case TeachRecord::Op::kConfirm:
      j["frame"] = r.frame;
      j["x_gt"] = VectorJson(r.x_gt);
      j["prediction"] = VectorJson(r.prediction);
      j["L_p2"] = r.L_p2;
      j["L_p3"] = r.L_p3;
      break;
    case TeachRecord::Op::kSkip:
      j["frame"] = r.frame;
      j["reason"] = r.reason;
      break;
    case TeachRecord::Op::kUndo:
      j["frame"] = r.frame;
      break;
    case TeachRecord::Op::kUpdateNow:
      break;
    case TeachRecord::Op::kCancelUpdate:
      j["update"] = r.update;
      break;
    case TeachRecord::Op::kUpdate:
      j["update"] = r.update;
      j["taught"] = r.taught;
      j["snapshot"] = r.snapshot;
      j["eval_L_p2"] = r.eval_L_p2;
      j["taught_L_p3"] = r.taught_L_p3;
      break;
  }
  return j.dump();
}

TeachJournalText ParseTeachJournal(const std::string& data, const std::string& name) {
  TeachJournalText out;
  size_t pos = 0, good_end = 0;
  int line = 0;
  while (pos < data.size()) {
    ++line;
    const size_t nl = data.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const std::string text = data.substr(pos, (complete ? nl : data.size()) - pos);
    const size_t next = complete ? nl + 1 : data.size();
    const bool last = next >= data.size();
    const std::string place = "line " + std::to_string(line);
    if (line == 1) {
      if (!complete || text.rfind(kHeaderPrefix, 0) != 0)
        ThrowUserError(name, place, std::string("expected \"") + kHeaderPrefix + "1\" (not a teaching journal?)");
      const std::string v = text.substr(std::strlen(kHeaderPrefix));
      if (v != "1" && v != std::to_string(kTeachJournalVersion)) {
        ThrowUserError(name, place, "version " + v + " is not one this teachbench reads (" +
                                        std::to_string(kTeachJournalVersion) + "); use a newer teachbench");
      }
      pos = good_end = next;
      continue;
    }
    std::string problem;
    TeachRecord r;
    if (!complete) {
      problem = "no newline at the end";
    } else if (text.size() < 10 || text[8] != ' ') {
      problem = "expected \"CRC32 JSON\"";
    } else {
      const std::string body = text.substr(9);
      char* end = nullptr;
      const std::string hex = text.substr(0, 8);
      const unsigned long crc = std::strtoul(hex.c_str(), &end, 16);
      if (end != hex.c_str() + 8) {
        problem = "checksum \"" + hex + "\" is not 8 hex digits";
      } else if (std::uint32_t(crc) != Crc32(body)) {
        char want[16];
        std::snprintf(want, sizeof want, "%08x", unsigned(Crc32(body)));
        problem = "checksum mismatch (stored " + hex + ", the record's is " + want + ")";
      } else {
        try {
          r = ParseRecord(body);
        } catch (const std::exception& e) {
          problem = std::string("bad record: ") + e.what();
        }
        if (problem.empty() && r.seq != long(out.records.size()) + 1)
          problem = "record number " + std::to_string(r.seq) + ", expected " + std::to_string(out.records.size() + 1);
      }
    }
    if (!problem.empty()) {
      if (!last) ThrowUserError(name, place, problem + "; the journal is damaged before its end (restore it from a backup, or cut it at this line to keep the records before it)");
      out.torn = name + ": " + place + ": torn last record dropped (" + problem + ")";
      break;
    }
    out.records.push_back(std::move(r));
    pos = good_end = next;
  }
  out.good_end = good_end;
  return out;
}

TeachJournal::TeachJournal(const std::string& path, bool writable) : path_(path) {
  const std::string& name = path;  // errors name the file as the user gave it
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  // a file cut before its header (killed while creating it) is a new journal
  if (!exists || (writable && st.st_size == 0)) {
    if (!writable) ThrowUserError(path, "", "no teaching journal here (is this a teaching session folder?)");
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) ThrowUserError(path, "", std::string("cannot create: ") + std::strerror(errno));
    if (!WriteAllAndSync(fd_, std::string(kHeaderPrefix) + std::to_string(kTeachJournalVersion) + "\n"))
      ThrowUserError(path, "", std::string("cannot write: ") + std::strerror(errno));
    return;
  }
  // read everything
  std::string data;
  {
    const int rfd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (rfd < 0) ThrowUserError(path, "", std::string("cannot open: ") + std::strerror(errno));
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(rfd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      data.append(buf, size_t(n));
    }
    ::close(rfd);
  }
  TeachJournalText parsed = ParseTeachJournal(data, name);
  records_ = std::move(parsed.records);
  torn_ = std::move(parsed.torn);
  const size_t good_end = parsed.good_end;
  if (!writable) return;
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) ThrowUserError(path, "", std::string("cannot open for writing: ") + std::strerror(errno));
  if (good_end < data.size()) {
    if (::ftruncate(fd_, off_t(good_end)) != 0 || ::fsync(fd_) != 0)
      ThrowUserError(path, "", std::string("cannot cut the torn record: ") + std::strerror(errno));
  }
}

TeachJournal::~TeachJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void TeachJournal::append(TeachRecord& record) {
  if (fd_ < 0) throw std::logic_error("TeachJournal::append: opened read-only");
  record.seq = long(records_.size()) + 1;
  const std::string body = TeachRecordJson(record);
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x ", unsigned(Crc32(body)));
  if (!WriteAllAndSync(fd_, crc + body + "\n"))
    ThrowUserError(path_, "", std::string("cannot append to the journal: ") + std::strerror(errno));
  records_.push_back(record);
}

}  // namespace tb
