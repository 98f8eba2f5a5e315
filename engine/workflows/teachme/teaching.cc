#include "engine/workflows/teachme/teaching.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/workflows/teachme/datasets.h"

namespace tb {

using nlohmann::json;

TeachingSession::TeachingSession(TeachMeModels models, const TeachSessionOptions& options,
                                 std::shared_ptr<const TeachMeEvaluator> evaluator)
    : models_(std::move(models)),
      options_(options),
      evaluator_(std::move(evaluator)),
      trainer_(models_.nao_vae, models_.policy, options.phase3, options.seed) {
  if (options.update_every < 1) throw std::invalid_argument("TeachingSession: update_every must be >= 1");
  TeachUpdateRow first;
  if (evaluator_) {
    TeachMeEvaluator ev = *evaluator_;
    first.eval = ev.evaluate(models_);
  }
  rows_.push_back(first);
}

TeachingSession::~TeachingSession() {
  if (job_.valid()) job_.wait();
}

Eigen::VectorXd TeachingSession::latent(const SkeletonJoints& calibrated) const {
  Eigen::MatrixXd x(1, kSkeletonFeatureCount);
  SkeletonFeatures(calibrated, x.row(0));
  return models_.skeleton_vae.encode(x).row(0).transpose();
}

Eigen::VectorXd TeachingSession::predict(const Eigen::VectorXd& z_s) const {
  return models_.predictFromLatent(z_s.transpose()).row(0).transpose();
}

bool TeachingSession::confirm(const Eigen::VectorXd& z_s, const Eigen::VectorXd& x_gt) {
  if (z_s.size() != models_.policy.spec().state_dim || x_gt.size() != kNaoArmJointCount)
    throw std::invalid_argument("TeachingSession::confirm: a latent of the policy's size and 10 joints");
  if (!z_s.allFinite() || !x_gt.allFinite())
    throw std::invalid_argument("TeachingSession::confirm: non-finite values");
  z_s_.push_back(z_s);
  x_gt_.push_back(x_gt);
  if (taught() - closed_ >= options_.update_every) {
    closed_ = int(taught());
    batch_ends_.push_back(closed_);
  }
  const bool idle = !job_.valid();
  startClosed();
  return idle && job_.valid();
}

bool TeachingSession::requestUpdate() {
  if (taught() == closed_) return false;
  closed_ = int(taught());
  batch_ends_.push_back(closed_);
  startClosed();
  return true;
}

void TeachingSession::undoLast() {
  if (!canUndo()) throw std::logic_error("TeachingSession::undoLast: the last frame's batch is closed");
  z_s_.pop_back();
  x_gt_.pop_back();
}

// Starts the next closed batch when no update runs (in sync mode: all of them).
void TeachingSession::startClosed() {
  if (deferred_) return;
  while (!job_.valid()) {
    auto next = std::find_if(batch_ends_.begin(), batch_ends_.end(), [&](int end) { return end > next_batch_start_; });
    if (next == batch_ends_.end()) return;
    start(*next - next_batch_start_);
    if (options_.async) return;
  }
}

void TeachingSession::start(int count) {
  Eigen::MatrixXd z(count, z_s_.front().size()), x(count, kNaoArmJointCount);
  for (int i = 0; i < count; ++i) {
    z.row(i) = z_s_[size_t(next_batch_start_ + i)].transpose();
    x.row(i) = x_gt_[size_t(next_batch_start_ + i)].transpose();
  }
  job_start_ = next_batch_start_;
  next_batch_start_ += count;
  job_end_ = next_batch_start_;
  auto work = [trainer = trainer_, z, x, evaluator = evaluator_, taught = job_end_,
               done = options_.async ? worker_done_ : std::function<void()>()]() mutable {
    TeachUpdateRow row;
    row.taught = taught;
    row.stats = trainer.update(z, x);
    if (evaluator) {
      TeachMeEvaluator ev = *evaluator;  // own FK buffers on this thread
      row.eval = ev.evaluate(trainer.policy(), trainer.naoVae());
    }
    if (done) done();
    return JobResult{std::move(trainer), row};
  };
  if (options_.async && executor_) {
    auto task = std::make_shared<std::packaged_task<JobResult()>>(std::move(work));
    job_ = AsyncUpdate<JobResult>(task->get_future());
    executor_([task] { (*task)(); });
  } else if (options_.async) {
    job_ = StartAsync(std::move(work));
  } else {
    JobResult r = work();
    trainer_ = std::move(r.trainer);
    models_.policy = trainer_.policy();
    rows_.push_back(r.row);
    frames_in_updates_ = job_end_;
  }
}

void TeachingSession::take() {
  JobResult r = job_.take();
  trainer_ = std::move(r.trainer);
  models_.policy = trainer_.policy();
  rows_.push_back(r.row);
  frames_in_updates_ = job_end_;
  startClosed();
}

bool TeachingSession::cancelFrom(int update) {
  // the running update is number rows_.size(); closed batches waiting after it follow
  std::vector<int> pending;
  for (int e : batch_ends_)
    if (e > next_batch_start_) pending.push_back(e);
  const int first_pending = int(rows_.size()) + (job_.valid() ? 1 : 0);
  int from = -1;
  if (job_.valid() && update == int(rows_.size())) {
    job_.wait();
    try {
      (void)job_.take();  // thrown away: the policy stays
    } catch (const std::exception&) {
    }
    from = job_start_;
  } else {
    const int k = update - first_pending;
    if (k < 0 || k >= int(pending.size())) return false;  // swapped in already, or never closed
    from = k == 0 ? next_batch_start_ : pending[size_t(k - 1)];
  }
  next_batch_start_ = std::min(next_batch_start_, from);
  closed_ = from;
  job_end_ = std::min<long>(job_end_, from);
  batch_ends_.erase(std::remove_if(batch_ends_.begin(), batch_ends_.end(), [&](int e) { return e > from; }),
                    batch_ends_.end());
  return true;
}

void TeachingSession::runPending(int before_update, const std::function<void()>& after_each) {
  const bool was = deferred_, async = options_.async;
  deferred_ = false;
  options_.async = false;
  for (;;) {
    auto next = std::find_if(batch_ends_.begin(), batch_ends_.end(), [&](int end) { return end > next_batch_start_; });
    if (next == batch_ends_.end() || job_.valid()) break;
    if (before_update > 0 && int(rows_.size()) >= before_update) break;
    start(*next - next_batch_start_);
    if (after_each) after_each();
  }
  options_.async = async;
  deferred_ = was;
}

bool TeachingSession::poll() {
  if (!job_.ready()) return false;
  take();
  return true;
}

void TeachingSession::wait() {
  while (job_.valid()) {
    job_.wait();
    take();
  }
}

bool TeachingSession::waitOne() {
  if (!job_.valid()) return false;
  job_.wait();
  take();
  return true;
}

void TeachingSession::flush() {
  requestUpdate();
  wait();
}

namespace {

json PpoJson(const PpoOptions& o) {
  return {{"epochs", o.epochs},       {"minibatch", o.minibatch_size}, {"clip", o.clip},
          {"entropy_coef", o.entropy_coef}, {"value_coef", o.value_coef},   {"lr", o.lr},
          {"weight_decay", o.weight_decay}, {"max_grad_norm", o.max_grad_norm}};
}

json StatsJson(const Phase3UpdateStats& s) {
  return {{"frames", s.frames},
          {"samples", s.samples},
          {"L_p3_sampled", s.mean_L_p3_sampled},
          {"L_p3_before", s.mean_L_p3_before},
          {"L_p3_after", s.mean_L_p3_after},
          {"entropy", s.ppo.entropy},
          {"approx_kl", s.ppo.approx_kl},
          {"clip_fraction", s.ppo.clip_fraction}};
}

json RowJson(const TeachUpdateRow& r) {
  json j = json::parse(TeachMeEvaluationToJson(r.eval));
  json out;
  out["taught"] = r.taught;
  for (const char* k : {"L_p2", "L_p3", "teacher_error_rad", "wrist_yaw_error_rad"})
    out[k] = j.contains(k) ? j[k] : json(nullptr);
  out["frames"] = j["frames"];
  out["per_class"] = j["per_class"];
  out["update"] = r.stats.frames ? StatsJson(r.stats) : json(nullptr);
  return out;
}

}  // namespace

std::string TeachUpdatesToJson(const std::vector<TeachUpdateRow>& rows) {
  json j;
  j["updates"] = json::array();
  for (const TeachUpdateRow& r : rows) j["updates"].push_back(RowJson(r));
  return j.dump();
}

TeachMeModels TeachingSession::result() const {
  TeachMeModels m = models_;
  TeachMeManifest& mf = m.manifest;
  const int updates = int(rows_.size()) - 1;
  if (updates == 0) return m;
  mf.phase = 3;
  mf.frames_taught += frames_in_updates_;
  mf.phase3_updates += updates;
  json p3;
  p3["ppo"] = PpoJson(options_.phase3.ppo);
  p3["batch"] = options_.update_every;
  p3["actions_per_frame"] = options_.phase3.actions_per_frame;
  p3["seed"] = options_.seed;
  p3["reward"] = "L_p3 = exp(-2 ||psi_r(z_r) - x_gt||_2) (TeachMe, n.d., eqs. 4-5)";
  p3["frames"] = frames_in_updates_;
  p3["updates"] = json::array();
  for (size_t i = 1; i < rows_.size(); ++i) p3["updates"].push_back(StatsJson(rows_[i].stats));
  // an earlier phase-3 run's record stays beside this one
  if (!m.manifest.phase3_json.empty()) p3["earlier"] = json::parse(m.manifest.phase3_json);
  mf.phase3_json = p3.dump();
  json data = mf.data_json.empty() ? json::object() : json::parse(mf.data_json);
  if (!data.contains("taught") || !data["taught"].is_array()) data["taught"] = json::array();
  data["taught"].push_back({{"source", options_.source}, {"frames", frames_in_updates_}});
  mf.data_json = data.dump();
  if (evaluator_) mf.metrics_json = TeachMeEvaluationToJson(rows_.back().eval);
  return m;
}

ScriptedTeacher::ScriptedTeacher(std::shared_ptr<const SkeletonFrameSet> frames) : frames_(std::move(frames)) {
  if (!frames_->hasTeacher()) throw std::invalid_argument("ScriptedTeacher: the frames need teacher poses");
}

SkeletonFrameSet MakeTeachingFrames(const RobotModel& nao, int frames, std::uint64_t seed,
                                    const std::vector<SkeletonMotion>& motions) {
  if (frames < 1) ThrowUserError("--frames", "", "expected at least 1 frame to teach");
  if (motions.empty()) throw std::invalid_argument("MakeTeachingFrames: no class");
  GeneratedFrameSetOptions g;
  g.motions = motions;
  g.frames_per_class = (frames + int(motions.size()) - 1) / int(motions.size());
  g.first_subject = TeachMeSubjects::kTeachFirst;
  g.subjects = TeachMeSubjects::kTeachCount;
  g.seed = seed * 1000 + 22;
  g.stride = 3;
  const SkeletonFrameSet all = GenerateFrameSet(nao, g);
  std::vector<int> rows = InterleaveClasses(all);
  rows.resize(size_t(frames));
  return all.subset(rows);
}

}  // namespace tb
