#include "engine/workflows/teachme/session.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/learning/model_files.h"
#include "engine/model/urdf_loader.h"
#include "engine/recording/recording_writer.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/workflows/teachme/evaluation.h"
#include "engine/workflows/teachme/taught_frames.h"

namespace tb {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The model folder's network files, with their CRC-32: a session replays to
// the same policy only from the same networks.
constexpr const char* kModelFiles[] = {"skeleton_vae.json", "skeleton_vae.pt", "nao_vae.json",
                                       "nao_vae.pt",        "policy.json",     "policy.pt"};

json ModelChecksums(const std::string& models) {
  json j = json::object();
  for (const char* f : kModelFiles) {
    const std::string path = models + "/" + f;
    if (!Exists(path)) continue;  // LoadTeachMeModels names what is missing
    char hex[16];
    std::snprintf(hex, sizeof hex, "%08x", unsigned(Crc32(ReadFile(path))));
    j[f] = hex;
  }
  return j;
}

}  // namespace

std::string TeachMeSessionManifestJson(const TeachMeSessionOptions& o) {
  json j;
  j["version"] = kTeachSessionVersion;
  j["kind"] = "teachme_teaching_session";
  j["clip"] = o.clip;
  j["models"] = o.models;
  j["models_crc32"] = ModelChecksums(o.models);
  j["options"] = {{"update_every", o.update_every},
                  {"seed", o.seed},
                  {"actions_per_frame", o.actions_per_frame},
                  {"eval_frames", o.eval_frames}};
  return j.dump(2) + "\n";
}

namespace {

TeachMeSessionOptions ReadManifest(const std::string& dir) {
  const std::string path = dir + "/" + kTeachSessionManifestFile;
  if (!Exists(path)) ThrowUserError(path, "", "no teaching session here (create one in the Teach tab)");
  return TeachMeSessionManifestFromJson(ReadFile(path), path, dir);
}

}  // namespace

TeachMeSessionOptions TeachMeSessionManifestFromJson(const std::string& text, const std::string& path,
                                                     const std::string& dir) {
  const JsonDocument doc = JsonDocument::Parse(text, path);
  const JsonValue j = doc.root();
  CheckFormatVersion(j, "teachme_teaching_session", kTeachSessionVersion, FormatKey::kRequired, "kind");
  TeachMeSessionOptions o;
  auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : dir + "/" + p; };
  for (const char* k : {"clip", "models"}) {
    const JsonValue v = j.find(k);
    if (!v) j.fail(k, "missing; add \"" + std::string(k) + "\": \"path\"");
    if (!v.isString() || v.asString().empty()) v.fail("expected a path, got " + v.shown());
    (std::string(k) == "clip" ? o.clip : o.models) = resolve(v.asString());
  }
  if (const JsonValue opt = j.find("options")) {
    if (!opt.isObject()) opt.fail("expected an object {\"update_every\": 8, ...}, got " + opt.shown());
    o.update_every = int(opt.integer("update_every", o.update_every, 1, 100000));
    o.seed = opt.has("seed") ? opt.get("seed").asUnsigned() : o.seed;
    o.actions_per_frame = int(opt.integer("actions_per_frame", o.actions_per_frame, 1, 4096));
    o.eval_frames = int(opt.integer("eval_frames", o.eval_frames, 0, 100000));
  }
  if (const JsonValue crcs = j.find("models_crc32")) {
    if (!crcs.isObject()) crcs.fail("expected an object {\"policy.pt\": \"0123abcd\", ...}, got " + crcs.shown());
    const json now = ModelChecksums(o.models);
    for (const JsonValue& crc : crcs.members()) {
      const std::string& file = crc.key();
      if (std::find(std::begin(kModelFiles), std::end(kModelFiles), file) == std::end(kModelFiles)) {
        const std::string near =
            DidYouMean(file, std::vector<std::string>(std::begin(kModelFiles), std::end(kModelFiles)));
        crc.fail("not a file of a model folder; " + (near.empty() ? std::string("remove it") : near));
      }
      const std::string have = now.contains(file) ? now[file].get<std::string>() : std::string("missing");
      if (!crc.isString() || crc.asString() != have)
        ThrowUserError(path, "models_crc32." + file,
                       o.models + "/" + file + " changed since the session started (CRC-32 " + have + ", the session's " +
                           (crc.isString() ? crc.asString() : std::string("?")) +
                           "); its policy would not replay. Restore that model folder, or start a new session");
    }
  }
  j.finishAll();
  return o;
}

std::unique_ptr<TeachMeSession> TeachMeSession::Create(const std::string& dir, const TeachMeSessionOptions& options,
                                                       bool async) {
  const std::string manifest = dir + "/" + kTeachSessionManifestFile;
  if (Exists(manifest)) ThrowUserError(manifest, "", "already exists; open it to resume");
  if (Exists(dir + "/" + kTeachJournalFile))
    ThrowUserError(dir + "/" + kTeachJournalFile, "", "a journal without session.json; move it away first");
  if (options.update_every < 1) ThrowUserError(dir, "update_every", "expected at least 1");
  TeachMeSessionOptions o = options;
  o.clip = fs::absolute(o.clip).lexically_normal().string();
  o.models = fs::absolute(o.models).lexically_normal().string();
  std::unique_ptr<TeachMeSession> s(new TeachMeSession());
  // load first, so a bad clip or model folder leaves no half-made session
  s->load(dir, o, /*read_only=*/true, async);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) ThrowUserError(dir, "", "cannot create the session folder: " + ec.message());
  WriteFileAtomic(manifest, TeachMeSessionManifestJson(o));
  s->read_only_ = false;
  s->journal_ = std::make_unique<TeachJournal>(dir + "/" + kTeachJournalFile, true);
  return s;
}

std::unique_ptr<TeachMeSession> TeachMeSession::Open(const std::string& dir, bool read_only, bool async) {
  std::unique_ptr<TeachMeSession> s(new TeachMeSession());
  s->load(dir, ReadManifest(dir), read_only, async);
  return s;
}

TeachMeSession::~TeachMeSession() {
  // a running update ends and is journalled with its snapshot (a failure here
  // loses nothing: opening the session again recomputes it from the confirms)
  try {
    if (teaching_) wait();
  } catch (const std::exception&) {
  }
}

void TeachMeSession::load(const std::string& dir, const TeachMeSessionOptions& o, bool read_only, bool async) {
  dir_ = dir;
  options_ = o;
  read_only_ = read_only;
  nao_ = std::make_unique<RobotModel>(LoadUrdf(NaoUrdfPath()));
  reward_ = std::make_unique<Lp2Reward>(*nao_);
  clip_ = std::make_shared<const SkeletonFrameSet>(LoadFrameSet(o.clip));
  if (clip_->rows() == 0) ThrowUserError(o.clip, "", "no frame of this clip can be taught (every frame was filtered out)");
  TeachMeModels models = LoadTeachMeModels(o.models);
  const Eigen::MatrixXd z = models.encodeSkeletons(clip_->features);
  latent_.resize(size_t(clip_->rows()));
  for (int i = 0; i < clip_->rows(); ++i) latent_[size_t(i)] = z.row(i).transpose();
  std::shared_ptr<const TeachMeEvaluator> evaluator;
  if (o.eval_frames > 0) {
    auto set = std::make_shared<const SkeletonFrameSet>(MakeEvaluationSet(*nao_, o.eval_frames, o.seed));
    evaluator = std::make_shared<const TeachMeEvaluator>(*nao_, set, models.skeleton_vae);
  }
  TeachSessionOptions so;
  so.update_every = o.update_every;
  so.phase3.actions_per_frame = o.actions_per_frame;
  so.seed = o.seed;
  so.async = false;  // the journal is replayed on this thread, then the session goes async
  so.source = "teaching session " + fs::absolute(dir).lexically_normal().string() + " (clip " + o.clip + ")";
  teaching_ = std::make_unique<TeachingSession>(std::move(models), so, evaluator);
  status_.assign(size_t(clip_->rows()), TeachFrameStatus::kUntaught);
  skip_reason_.assign(size_t(clip_->rows()), "");
  addCurvePoint(0, 0);
  const std::string journal_path = dir + "/" + kTeachJournalFile;
  if (Exists(journal_path) || !read_only) {
    if (Exists(dir + "/" + kTeachSessionManifestFile))
      journal_ = std::make_unique<TeachJournal>(journal_path, !read_only);
  }
  if (journal_) {
    // closed batches run when the next record could cancel them no more:
    // before a cancel, those numbered below it; the rest at the end
    teaching_->setDeferred(true);
    const auto each = [this] { handleUpdates(); };  // the curve point of an update needs its own policy
    for (const TeachRecord& r : journal_->records()) {
      if (r.op == TeachRecord::Op::kCancelUpdate) teaching_->runPending(r.update, each);
      apply(r, true);
    }
    teaching_->runPending(0, each);
    teaching_->setDeferred(false);
  }
  teaching_->setAsync(async);
}

void TeachMeSession::apply(const TeachRecord& r, bool replaying) {
  const std::string place = "line " + std::to_string(r.seq + 1);
  auto bad = [&](const std::string& what) {
    if (replaying) ThrowUserError(journal_ ? journal_->path() : std::string(kTeachJournalFile), place, what);
    throw std::invalid_argument("TeachMeSession: " + what);
  };
  const bool framed = r.op == TeachRecord::Op::kConfirm || r.op == TeachRecord::Op::kSkip || r.op == TeachRecord::Op::kUndo;
  if (framed && (r.frame < 0 || r.frame >= frames()))
    bad("frame " + std::to_string(r.frame) + " is not one of the clip's " + std::to_string(frames()) +
        " kept frames (0.." + std::to_string(frames() - 1) + ")");
  switch (r.op) {
    case TeachRecord::Op::kConfirm:
      status_[size_t(r.frame)] = TeachFrameStatus::kTaught;
      skip_reason_[size_t(r.frame)].clear();
      confirmed_frames_.push_back(r.frame);
      confirmed_poses_.push_back(r.x_gt);
      confirmed_records_.push_back(r);
      teaching_->confirm(latent_[size_t(r.frame)], r.x_gt);
      break;
    case TeachRecord::Op::kSkip:
      status_[size_t(r.frame)] = TeachFrameStatus::kSkipped;
      skip_reason_[size_t(r.frame)] = r.reason;
      break;
    case TeachRecord::Op::kUndo: {
      if (!teaching_->canUndo() || confirmed_frames_.empty() || confirmed_frames_.back() != r.frame)
        bad("undo of frame " + std::to_string(r.frame) + " does not match the last undoable confirm");
      teaching_->undoLast();
      confirmed_frames_.pop_back();
      confirmed_poses_.pop_back();
      confirmed_records_.pop_back();
      status_[size_t(r.frame)] = taughtPose(r.frame) ? TeachFrameStatus::kTaught : TeachFrameStatus::kUntaught;
      break;
    }
    case TeachRecord::Op::kUpdateNow:
      teaching_->requestUpdate();
      break;
    case TeachRecord::Op::kUpdate:
      break;  // what an update gave, for readers; replaying recomputes it
    case TeachRecord::Op::kCancelUpdate:
      if (!teaching_->cancelFrom(r.update))
        bad("cancel of update " + std::to_string(r.update) + ", which was neither running nor waiting");
      break;
  }
}

const Eigen::VectorXd& TeachMeSession::latent(int frame) { return latent_.at(size_t(frame)); }

Eigen::VectorXd TeachMeSession::predict(int frame) { return teaching_->predict(latent(frame)); }

double TeachMeSession::lp2(int frame, const Eigen::VectorXd& q) { return reward_->evaluate(skeleton(frame), q).L_p2; }

const Eigen::VectorXd* TeachMeSession::taughtPose(int frame) const {
  for (size_t i = confirmed_frames_.size(); i-- > 0;)
    if (confirmed_frames_[i] == frame) return &confirmed_poses_[i];
  return nullptr;
}

int TeachMeSession::firstUntaught() const {
  for (int i = 0; i < frames(); ++i)
    if (status_[size_t(i)] == TeachFrameStatus::kUntaught) return i;
  return frames();
}

int TeachMeSession::taughtCount() const {
  int n = 0;
  for (TeachFrameStatus s : status_) n += s == TeachFrameStatus::kTaught;
  return n;
}

bool TeachMeSession::confirm(int frame, const Eigen::VectorXd& x_gt) {
  if (read_only_) throw std::logic_error("TeachMeSession: read-only");
  if (frame < 0 || frame >= frames()) throw std::invalid_argument("TeachMeSession::confirm: no such frame");
  if (x_gt.size() != kNaoArmJointCount || !x_gt.allFinite())
    throw std::invalid_argument("TeachMeSession::confirm: 10 finite joint angles");
  const NaoArmKinematics& k = reward_->kinematics();
  TeachRecord r;
  r.op = TeachRecord::Op::kConfirm;
  r.frame = frame;
  r.x_gt = x_gt.cwiseMax(k.lower()).cwiseMin(k.upper());
  r.prediction = predict(frame);
  r.L_p2 = lp2(frame, r.x_gt);
  r.L_p3 = RewardLp3(r.prediction, r.x_gt);
  journal_->append(r);  // on disk before anything changes
  const bool was_updating = teaching_->updating();
  apply(r, false);
  return !was_updating && teaching_->updating();
}

void TeachMeSession::skip(int frame, const std::string& reason) {
  if (read_only_) throw std::logic_error("TeachMeSession: read-only");
  if (frame < 0 || frame >= frames()) throw std::invalid_argument("TeachMeSession::skip: no such frame");
  TeachRecord r;
  r.op = TeachRecord::Op::kSkip;
  r.frame = frame;
  r.reason = reason;
  journal_->append(r);
  apply(r, false);
}

bool TeachMeSession::canUndo() const { return !read_only_ && teaching_->canUndo() && !confirmed_frames_.empty(); }

int TeachMeSession::undo() {
  if (!canUndo()) return -1;
  TeachRecord r;
  r.op = TeachRecord::Op::kUndo;
  r.frame = confirmed_frames_.back();
  journal_->append(r);
  apply(r, false);
  return r.frame;
}

bool TeachMeSession::requestUpdate() {
  if (read_only_ || teaching_->taught() == 0 || !teaching_->canUndo()) return false;  // nothing unclosed
  TeachRecord r;
  r.op = TeachRecord::Op::kUpdateNow;
  journal_->append(r);
  apply(r, false);
  return true;
}

int TeachMeSession::cancelUpdate() {
  const int k = teaching_->runningUpdate();
  if (read_only_ || k == 0) return 0;
  TeachRecord r;
  r.op = TeachRecord::Op::kCancelUpdate;
  r.update = k;
  journal_->append(r);
  apply(r, false);
  return k;
}

void TeachMeSession::addCurvePoint(int update, long taught) {
  TeachCurvePoint p;
  p.update = update;
  p.taught = taught;
  const TeachUpdateRow& row = teaching_->updates()[size_t(update)];
  p.eval_L_p2 = row.eval.all.frames == 0 ? kNaN : row.eval.all.L_p2;
  p.taught_L_p3 = kNaN;
  if (taught > 0) {
    double sum = 0.0;
    Eigen::MatrixXd z(taught, latent_.front().size());
    for (long i = 0; i < taught; ++i) z.row(i) = latent_[size_t(confirmed_frames_[size_t(i)])].transpose();
    const Eigen::MatrixXd pred = teaching_->models().predictFromLatent(z);
    for (long i = 0; i < taught; ++i) sum += RewardLp3(pred.row(i).transpose(), confirmed_poses_[size_t(i)]);
    p.taught_L_p3 = sum / double(taught);
  }
  curve_.push_back(p);
}

bool TeachMeSession::poll() {
  teaching_->poll();
  return handleUpdates();
}

bool TeachMeSession::handleUpdates() {
  bool any = false;
  int journalled = 0;
  if (journal_)
    for (const TeachRecord& r : journal_->records()) journalled += r.op == TeachRecord::Op::kUpdate;
  while (int(teaching_->updates().size()) - 1 > updates_taken_) {
    const int k = ++updates_taken_;
    const TeachUpdateRow& row = teaching_->updates()[size_t(k)];
    addCurvePoint(k, row.taught);
    any = true;
    if (read_only_ || !journal_) continue;
    char stem[32];
    std::snprintf(stem, sizeof stem, "snapshots/policy_%03d", k);
    if (k <= journalled && Exists(dir_ + "/" + stem + ".pt")) continue;  // recorded before a restart
    fs::create_directories(dir_ + "/snapshots");
    SaveModel(dir_ + "/" + stem, teaching_->policy());
    if (k <= journalled) continue;
    TeachRecord r;
    r.op = TeachRecord::Op::kUpdate;
    r.update = k;
    r.taught = row.taught;
    r.snapshot = stem;
    r.eval_L_p2 = curve_.back().eval_L_p2;
    r.taught_L_p3 = curve_.back().taught_L_p3;
    if (!std::isfinite(r.eval_L_p2)) r.eval_L_p2 = 0.0;
    journal_->append(r);
  }
  return any;
}

void TeachMeSession::wait() {
  handleUpdates();
  while (teaching_->waitOne()) handleUpdates();
}

void TeachMeSession::exportTaughtCsv(const std::string& path) const {
  std::vector<TaughtRow> rows;
  for (size_t i = 0; i < confirmed_frames_.size(); ++i) {
    TaughtRow r;
    r.clip = options_.clip;
    r.frame = clip_->frame[size_t(confirmed_frames_[i])];
    r.q = confirmed_poses_[i];
    rows.push_back(r);
  }
  WriteTaughtCsv(path, rows);
}

void TeachMeSession::exportTaughtRecording(const std::string& dir, bool overwrite) const {
  std::vector<std::string> cols = {"t", "frame", "file_frame"}, units = {"-", "-", "-"};
  for (int i = 0; i < kTeachMeLatentDim; ++i) cols.push_back("z_s_" + std::to_string(i)), units.push_back("-");
  for (const char* n : kNaoArmJointNames) cols.push_back(n), units.push_back("rad");
  for (const char* n : kNaoArmJointNames) cols.push_back(std::string("pred_") + n), units.push_back("rad");
  cols.push_back("L_p2"), units.push_back("-");
  cols.push_back("L_p3"), units.push_back("-");
  for (int k = 1; k <= kNtuJointCount; ++k)
    for (const char* a : {"x", "y", "z"}) cols.push_back("j" + std::to_string(k) + "_" + a), units.push_back("m");
  RecordingInfo info;
  info.scene = "nao_teaching";
  info.seed = options_.seed;
  info.attributes["kind"] = "teachme_taught_frames";
  info.attributes["session"] = fs::absolute(dir_).lexically_normal().string();
  info.attributes["clip"] = options_.clip;
  info.attributes["models"] = options_.models;
  RecordingWriterOptions wo;
  wo.overwrite = overwrite;
  RecordingWriter w;
  w.create(dir, info, wo);
  const int stream = w.addStream("taught", StreamKind::kCustom, cols, units, 0.0);
  w.start();
  Eigen::VectorXd row(Eigen::Index(cols.size()));
  for (size_t i = 0; i < confirmed_records_.size(); ++i) {
    const TeachRecord& r = confirmed_records_[i];
    Eigen::Index c = 0;
    row[c++] = double(i);
    row[c++] = r.frame;
    row[c++] = clip_->frame[size_t(r.frame)];
    row.segment(c, kTeachMeLatentDim) = latent_[size_t(r.frame)];
    c += kTeachMeLatentDim;
    row.segment(c, kNaoArmJointCount) = r.x_gt;
    c += kNaoArmJointCount;
    row.segment(c, kNaoArmJointCount) = r.prediction;
    c += kNaoArmJointCount;
    row[c++] = r.L_p2;
    row[c++] = r.L_p3;
    row.segment(c, kSkeletonFeatureCount) = clip_->features.row(r.frame).transpose();
    w.append(stream, row);
  }
  w.close();
}

std::string ReplayTeachMeSession(const std::string& session_dir, const std::string& out, bool overwrite,
                                 const std::string& taught_csv, const std::string& recording) {
  std::unique_ptr<TeachMeSession> s = TeachMeSession::Open(session_dir, /*read_only=*/true, /*async=*/false);
  s->wait();
  if (!out.empty()) SaveTeachMeModels(s->result(), out, overwrite);
  if (!taught_csv.empty()) s->exportTaughtCsv(taught_csv);
  if (!recording.empty()) s->exportTaughtRecording(recording, overwrite);
  int skipped = 0;
  for (int i = 0; i < s->frames(); ++i) skipped += s->status(i) == TeachFrameStatus::kSkipped;
  json j;
  j["session"] = session_dir;
  j["models"] = out;
  j["taught_csv"] = taught_csv;
  j["recording"] = recording;
  j["frames_taught"] = s->teaching().taught();
  j["frames_in_updates"] = s->curve().back().taught;
  j["updates"] = int(s->curve().size()) - 1;
  j["skipped"] = skipped;
  if (!s->resumeReport().empty()) j["torn"] = s->resumeReport();
  return j.dump();
}

}  // namespace tb
