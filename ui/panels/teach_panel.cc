#include "ui/panels/teach_panel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include <imgui.h>

#include "engine/core/error.h"
#include "engine/learning/backend.h"
#include "engine/scene/scene.h"
#include "engine/skeleton/skeleton_draw.h"
#include "engine/workflows/teachme/rewards.h"
#include "engine/workflows/teachme/teachme_cli.h"
#include "engine/core/atomic_file.h"
#include "ui/gui_settings.h"
#include "ui/panels/panels.h"
#include "ui/widgets/plot.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

// The skeleton stands this far to the robot's right (m, robot torso y), so
// from the front the two face the viewer side by side.
constexpr double kSkeletonOffsetY = -0.38;

void CopyTo(char* buf, size_t n, const std::string& s) {
  std::strncpy(buf, s.c_str(), n - 1);
  buf[n - 1] = '\0';
}

// NAO arm mirror: pitch the same, roll and yaw angles negated (the limits are
// mirror images: LShoulderRoll -0.31..1.33 vs RShoulderRoll -1.33..0.31, ...).
Eigen::VectorXd Mirror(const Eigen::VectorXd& q, bool left_to_right) {
  Eigen::VectorXd out = q;
  const int from = left_to_right ? 0 : 5, to = left_to_right ? 5 : 0;
  out[to + 0] = q[from + 0];
  for (int k = 1; k < 5; ++k) out[to + k] = -q[from + k];
  return out;
}

}  // namespace

TeachPanel::TeachPanel(Workbench& wb) : wb_(wb) {
  wb_.onSceneOpened([this] { rebind(); });
  const std::string assets = AssetsDir();
  // the defaults go into the output folder; the models folder and the last
  // session are remembered across restarts
  CopyTo(models_buf_, sizeof models_buf_, wb_.setting("teach.models", wb_.outputPath("models/teachme")));
  CopyTo(session_buf_, sizeof session_buf_, wb_.setting("teach.session", wb_.outputPath("teach_session")));
  CopyTo(clip_buf_, sizeof clip_buf_, wb_.setting("teach.clip", assets + "/skeletons/waving_s01.skeleton"));
  CopyTo(taught_buf_, sizeof taught_buf_, wb_.outputPath("TAUGHT.csv"));
  CopyTo(models_out_buf_, sizeof models_out_buf_, wb_.outputPath("models/teachme_taught"));
  rebind();
}

TeachPanel::~TeachPanel() = default;

UiRect TeachPanel::itemRect(const std::string& name) const { return rects_.find(name); }
void TeachPanel::remember(const std::string& name) { rects_.rememberLastItem(name); }

void TeachPanel::setPaths(const std::string& clip, const std::string& models, const std::string& dir) {
  CopyTo(clip_buf_, sizeof clip_buf_, clip);
  CopyTo(models_buf_, sizeof models_buf_, models);
  CopyTo(session_buf_, sizeof session_buf_, dir);
}

void TeachPanel::rebind() {
  robot_ = -1;
  kin_.reset();
  Simulation* sim = wb_.simulation();
  if (!sim) return;
  const std::string wanted = sim->scene().desc().workflow.robot;
  for (int r = 0; r < sim->numRobots() && robot_ < 0; ++r) {
    const RobotModel& m = sim->robot(r).model;
    if (!wanted.empty() && sim->robot(r).desc.name != wanted) continue;
    bool all = true;
    for (int k = 0; k < kNaoArmJointCount; ++k) {
      const int j = m.jointIndex(kNaoArmJointNames[size_t(k)]);
      if (j < 0 || m.joints[size_t(j)].dof < 0) {
        all = false;
        break;
      }
      dofs_[size_t(k)] = m.joints[size_t(j)].dof;
    }
    if (all) robot_ = r;
  }
  if (robot_ >= 0) kin_ = std::make_unique<NaoArmKinematics>(sim->robot(robot_).model);
  if (session_ && robot_ >= 0) showFrame(frame_);
}

Eigen::VectorXd TeachPanel::armPose() const {
  Eigen::VectorXd q10 = Eigen::VectorXd::Zero(kNaoArmJointCount);
  const Simulation* sim = const_cast<Workbench&>(wb_).simulation();
  if (!sim || robot_ < 0) return q10;
  const Eigen::VectorXd q = sim->world().q(sim->robot(robot_).world_index);
  for (int k = 0; k < kNaoArmJointCount; ++k) q10[k] = q[dofs_[size_t(k)]];
  return q10;
}

void TeachPanel::setArmPose(const Eigen::VectorXd& q10) {
  Simulation* sim = wb_.simulation();
  if (!sim || robot_ < 0 || !kin_) return;
  Eigen::VectorXd q = sim->world().q(sim->robot(robot_).world_index);
  const Eigen::VectorXd c = q10.cwiseMax(kin_->lower()).cwiseMin(kin_->upper());
  for (int k = 0; k < kNaoArmJointCount; ++k) q[dofs_[size_t(k)]] = c[k];
  sim->setJointPositions(robot_, q);
}

Eigen::VectorXd TeachPanel::startPose(int f) {
  const Eigen::VectorXd pred = session_->predict(f);
  if (start_pose_ == StartPose::kPrediction) return pred;
  for (int p = f - 1; p >= 0; --p) {
    const Eigen::VectorXd* x = session_->taughtPose(p);
    if (!x) continue;
    if (start_pose_ == StartPose::kPreviousTaught) return *x;
    // the previous frame's teacher pose, moved as the policy's answer moves
    return *x + (pred - session_->predict(p));
  }
  return pred;
}

void TeachPanel::showFrame(int f) {
  if (!session_) return;
  frame_ = std::clamp(f, 0, session_->frames() - 1);
  jump_to_ = frame_;
  prediction_ = session_->predict(frame_);
  const Eigen::VectorXd* taught = session_->taughtPose(frame_);
  setArmPose(taught ? *taught : startPose(frame_));
  refreshLive();
}

void TeachPanel::refreshLive() {
  if (!session_ || robot_ < 0) return;
  const Eigen::VectorXd q = armPose();
  live_lp2_ = session_->lp2(frame_, q);
  live_lp3_ = RewardLp3(prediction_, q);
}

// The session's policy update as a workbench job: the job's thread does the
// update's work (the status bar shows it, with Cancel), and its end, at a
// frame's sync point, swaps it in, or drops it when Cancel was pressed.
void TeachPanel::runUpdate(std::function<void()> work) {
  const int update = session_->teaching().runningUpdate();
  const long frames = session_->teaching().taught();
  ++update_jobs_;
  wb_.startJob(
      "phase-3 update " + std::to_string(update),
      [work = std::move(work), update, frames, hook = before_update_work_](Job::Context& ctx) {
        ctx.progress(0.0, "policy update " + std::to_string(update) + " (" + std::to_string(frames) +
                              " frames taught); keep teaching");
        if (hook) hook();
        work();
        ctx.progress(1.0);
      },
      [this, session = session_.get(), update](Job& job) {
        if (session_.get() == session && !wb_.closing()) updateEnded(job, update);
      });
}

void TeachPanel::updateEnded(Job& job, int update) {
  if (job.cancelRequested() && session_->teaching().runningUpdate() == update) {
    try {
      session_->cancelUpdate();
      wb_.post(Message::kInfo, "phase-3 update " + std::to_string(update) +
                                   " cancelled; the policy is unchanged, its frames go into the next update");
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
    return;
  }
  if (session_->poll()) {  // (the next waiting batch, if any, starts here: its own job)
    const TeachCurvePoint& p = session_->curve().back();
    prediction_ = session_->predict(frame_);
    wb_.post(Message::kInfo, "policy update " + std::to_string(p.update) + " swapped in (" + std::to_string(p.taught) +
                                 " frames)");
  }
}

void TeachPanel::afterSessionOpened() {
  // updates replayed on opening ran on this thread; the next ones run as jobs
  session_->setExecutor([this](std::function<void()> work) { runUpdate(std::move(work)); });
  if (Simulation* sim = wb_.simulation(); sim && pause_while_teaching_) sim->control().pause();
  if (!session_->resumeReport().empty()) wb_.post(Message::kWarning, session_->resumeReport());
  wb_.post(Message::kInfo, "teaching session " + session_->dir() + ": " + std::to_string(session_->taughtCount()) +
                               " of " + std::to_string(session_->frames()) + " frames taught");
  CopyTo(session_buf_, sizeof session_buf_, session_->dir());
  wb_.setSetting("teach.session", std::filesystem::absolute(session_->dir()).string());
  wb_.setSetting("teach.models", std::filesystem::absolute(session_->options().models).string());
  wb_.setSetting("teach.clip", std::filesystem::absolute(session_->options().clip).string());
  CopyTo(models_buf_, sizeof models_buf_, wb_.setting("teach.models"));
  showFrame(std::min(session_->firstUntaught(), session_->frames() - 1));
  // frame the robot and the skeleton beside it
  if (Simulation* sim = wb_.simulation(); sim && robot_ >= 0) {
    const SimRobot& r = sim->robot(robot_);
    const int torso = std::max(0, r.model.linkIndex("torso"));
    const Eigen::Isometry3d t = sim->world().linkPose(r.world_index, torso);
    double vx, vy, vw, vh;
    wb_.viewRect(&vx, &vy, &vw, &vh);
    const double aspect = vh > 0 && vw > 0 ? std::max(1.0, vh / vw) : 1.0;  // a tall view is narrow
    wb_.camera().frame(t * Eigen::Vector3d(0, 0.4 * kSkeletonOffsetY, 0.0), 0.48 * aspect);
  }
}

bool TeachPanel::newSession(const std::string& clip, const std::string& models, const std::string& dir) {
  try {
    TeachMeSessionOptions o;
    o.clip = clip;
    o.models = models;
    o.update_every = update_every_;
    o.eval_frames = eval_frames_;
    session_.reset();
    MakeParentFolders(dir);
    session_ = TeachMeSession::Create(dir, o);
    afterSessionOpened();
    return true;
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
  return false;
}

bool TeachPanel::openSession(const std::string& dir) {
  try {
    session_.reset();
    session_ = TeachMeSession::Open(dir);
    afterSessionOpened();
    return true;
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
  return false;
}

void TeachPanel::confirm() {
  if (!session_ || robot_ < 0) return;
  try {
    const int f = frame_;
    if (session_->confirm(f, armPose()))
      wb_.post(Message::kInfo, "policy update started (" + std::to_string(session_->teaching().taught()) +
                                   " frames taught); keep teaching");
    else
      wb_.post(Message::kInfo, "frame " + std::to_string(f) + " taught: " + std::to_string(session_->taughtCount()) +
                                   " of " + std::to_string(session_->frames()) + " frames taught");
    if (!auto_advance_) return showFrame(f);
    int n = f + 1;
    while (n < session_->frames() && session_->status(n) != TeachFrameStatus::kUntaught) ++n;
    if (n >= session_->frames()) n = session_->firstUntaught();
    if (n >= session_->frames()) {
      wb_.post(Message::kInfo, "every frame of the clip is taught or skipped");
      n = f;
    }
    showFrame(n);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
}

void TeachPanel::skip(const std::string& reason) {
  if (!session_) return;
  if (session_->status(frame_) == TeachFrameStatus::kTaught) {
    wb_.post(Message::kWarning, "frame " + std::to_string(frame_) + " is taught; undo it (Ctrl+Z) to skip it");
    return;
  }
  try {
    session_->skip(frame_, reason);
    if (auto_advance_) showFrame(frame_ + 1);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
}

void TeachPanel::next() { showFrame(frame_ + 1); }
void TeachPanel::previous() { showFrame(frame_ - 1); }
void TeachPanel::jump(int f) { showFrame(f); }

void TeachPanel::undo() {
  if (!session_) return;
  try {
    const int f = session_->undo();
    if (f < 0) {
      wb_.post(Message::kWarning, "nothing to undo: the last confirmed frames are in a policy update already");
      return;
    }
    wb_.post(Message::kInfo, "undid frame " + std::to_string(f));
    showFrame(f);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
}

void TeachPanel::updateNow() {
  if (session_ && !session_->requestUpdate()) wb_.post(Message::kInfo, "no new taught frame for an update");
}

void TeachPanel::mirror(bool left_to_right) {
  setArmPose(Mirror(armPose(), left_to_right));
  refreshLive();
}

void TeachPanel::handleKeys() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || !session_) return;
  if (ImGui::IsKeyPressed(kKeyEnter, false)) wb_.enqueue([this] { confirm(); });
  if (ImGui::IsKeyPressed(kKeySpace, false)) {
    const std::string reason = reason_buf_;
    wb_.enqueue([this, reason] { skip(reason); });
  }
  if (ImGui::IsKeyPressed(kKeyRight, true)) wb_.enqueue([this] { next(); });
  if (ImGui::IsKeyPressed(kKeyLeft, true)) wb_.enqueue([this] { previous(); });
  if (io.KeyCtrl && ImGui::IsKeyPressed('Z', false)) wb_.enqueue([this] { undo(); });
}

void TeachPanel::draw() {
  if (!TorchAvailable()) {
    ImGui::TextWrapped("%s", NoTorchMessage());
    return;
  }
  Simulation* sim = wb_.simulation();
  if (!sim || robot_ < 0) {
    if (sim) rebind();
    if (robot_ < 0) {
      ImGui::TextWrapped("This tab teaches a NAO (the nao_teaching scene): open a scene with a robot that has "
                         "the 10 NAO arm joints.");
      return;
    }
  }
  if (session_) {
    // a finished update is swapped in by its job's end (updateEnded)
    if (pause_while_teaching_ && !sim->control().paused()) sim->control().pause();
    refreshLive();
    handleKeys();
  }
  drawSessionBox();
  if (!session_) return;
  drawNavigator();
  drawPosing();
  drawUpdates();
  drawExport();
  drawSkeleton();
}

bool TeachPanel::exportTaught(const std::string& path) {
  if (!session_) return false;
  try {
    MakeParentFolders(path);
    session_->exportTaughtCsv(path);
    wb_.post(Message::kInfo, "wrote " + path + " (" + std::to_string(session_->teaching().taught()) + " taught frames)");
    return true;
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
  return false;
}

bool TeachPanel::saveModels(const std::string& dir) {
  if (!session_) return false;
  try {
    MakeParentFolders(dir);
    SaveTeachMeModels(session_->result(), dir, /*overwrite=*/true);
    wb_.post(Message::kInfo, "saved the models to " + dir);
    return true;
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
  return false;
}

void TeachPanel::drawExport() {
  if (!ImGui::CollapsingHeader("Export")) return;
  ImGui::SetNextItemWidth(-150);
  ImGui::InputText("##taught", taught_buf_, sizeof taught_buf_);
  ImGui::SameLine();
  if (ImGui::Button("Export TAUGHT.csv")) wb_.enqueue([this, p = std::string(taught_buf_)] { exportTaught(p); });
  remember("export_taught");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("clip, frame and the 10 joints of every confirm: teachbench teachme finetune --taught");
  ImGui::SetNextItemWidth(-150);
  ImGui::InputText("##models_out", models_out_buf_, sizeof models_out_buf_);
  ImGui::SameLine();
  if (ImGui::Button("Save models")) wb_.enqueue([this, p = std::string(models_out_buf_)] { saveModels(p); });
  remember("save_models");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("the model folder with the current policy (teachme evaluate reads it); the same as "
                      "teachbench teachme replay SESSION --out");
}

// Phases 1-2 in a background job into `out` (its folders made as needed).
// Nothing is written until the models are complete: a cancel leaves no
// model folder, and the status says where it stopped.
void TeachPanel::startPretrain(const std::string& out) {
  try {
    MakeParentFolders(out);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
    return;
  }
  pretraining_ = true;
  TeachMePretrainCliOptions o;
  o.out = out;
  o.frames = pretrain_frames_;
  o.eval_frames = 200;
  auto where = std::make_shared<std::string>();  // the stage reached, for a cancel's message
  wb_.startJob(
      "TeachMe pretrain",
      [o, where](Job::Context& ctx) {
        RunTeachMePretrain(o, [&ctx, where](const std::string& stage, double fraction, const std::string&) {
          if (ctx.cancelled()) throw JobCancelled();
          char b[96];
          std::snprintf(b, sizeof b, "%s at %.0f %%", stage.c_str(), 100 * fraction);
          *where = b;
          ctx.progress(fraction, stage);
        });
      },
      [this, out, where](Job& job) {
        pretraining_ = false;
        if (job.cancelRequested() && !tb::Exists(std::filesystem::path(out) / "teachme.json")) {
          wb_.post(Message::kInfo, "TeachMe pretrain cancelled (" + *where + "); no model folder written at " + out);
          return;
        }
        if (!job.error().empty()) {
          wb_.post(Message::kError, "TeachMe pretrain: " + job.error());
          return;
        }
        wb_.setSetting("teach.models", std::filesystem::absolute(out).string());
        wb_.post(Message::kInfo, "pretrained the TeachMe models into " + out);
      });
}

void TeachPanel::drawSessionBox() {
  if (!ImGui::CollapsingHeader("Session", session_ ? 0 : ImGuiTreeNodeFlags_DefaultOpen)) {
    if (session_) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextDisabled("%s", session_->dir().c_str());
      ImGui::PopTextWrapPos();
    }
    return;
  }
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("clip", clip_buf_, sizeof clip_buf_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("an NTU .skeleton file (real or generated: teachbench skeleton generate)");
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("models", models_buf_, sizeof models_buf_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("a model folder (teachbench teachme pretrain --out)");
  // A first-time user has no model folder: say so and offer to make one here.
  {
    std::error_code ec;
    const std::string m = models_buf_;
    if (!m.empty() && !std::filesystem::exists(std::filesystem::path(m) / "teachme.json", ec)) {
      ImGui::PushTextWrapPos(0.0f);
      if (pretraining_)
        ImGui::TextColored(ImVec4(0.9f, 0.8f, 0.4f, 1), "pretraining %s (phases 1-2; see the status bar)", m.c_str());
      else
        ImGui::TextColored(ImVec4(0.9f, 0.6f, 0.3f, 1), "no model folder at %s yet", m.c_str());
      ImGui::PopTextWrapPos();
      if (!pretraining_) {
        ImGui::SetNextItemWidth(150);
        ImGui::InputInt("frames##pretrain", &pretrain_frames_, 10000, 100000);
        pretrain_frames_ = std::clamp(pretrain_frames_, 4096, 5000000);
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("phase-2 frames (the paper: 500000, about 5 minutes here; 100000 about a minute)");
        ImGui::SameLine();
        if (ImGui::Button("Pretrain here")) startPretrain(m);
        remember("pretrain");
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("phases 1 and 2 on generated skeletons (as teachbench teachme pretrain --out %s)", m.c_str());
      }
    }
  }
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("session", session_buf_, sizeof session_buf_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("the folder where the journal goes (session.json, journal.tbj, snapshots/)");
  ImGui::SetNextItemWidth(100);
  ImGui::InputInt("update every", &update_every_);
  update_every_ = std::clamp(update_every_, 1, 100000);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("confirmed frames per policy update (TeachMe, n.d.: 64); for new sessions");
  if (ImGui::Button("New session")) {
    const std::string c = clip_buf_, m = models_buf_, d = session_buf_;
    wb_.enqueue([this, c, m, d] { newSession(c, m, d); });
  }
  remember("new_session");
  ImGui::SameLine();
  if (ImGui::Button("Open session")) {
    const std::string d = session_buf_;
    wb_.enqueue([this, d] { openSession(d); });
  }
  remember("open_session");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("resume a session: its journal is replayed, then the first untaught frame shows");
}

void TeachPanel::drawScrubber() {
  const int n = session_->frames();
  const float w = std::max(50.0f, ImGui::GetContentRegionAvail().x), h = 18.0f;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("scrubber", ImVec2(w, h));
  remember("scrubber");
  if (ImGui::IsItemActive()) {
    const int f = std::clamp(int((ImGui::GetIO().MousePos.x - p0.x) / w * n), 0, n - 1);
    if (f != frame_) wb_.enqueue([this, f] { jump(f); });
  }
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + w, p0.y + h), IM_COL32(60, 60, 60, 255));
  for (int i = 0; i < n; ++i) {
    const TeachFrameStatus s = session_->status(i);
    if (s == TeachFrameStatus::kUntaught) continue;
    const float x0 = p0.x + w * float(i) / float(n), x1 = std::max(x0 + 1.0f, p0.x + w * float(i + 1) / float(n));
    dl->AddRectFilled(ImVec2(x0, p0.y + 2), ImVec2(x1, p0.y + h - 2),
                      s == TeachFrameStatus::kTaught ? IM_COL32(70, 190, 90, 255) : IM_COL32(230, 150, 40, 255));
  }
  const float xc = p0.x + w * (float(frame_) + 0.5f) / float(n);
  dl->AddLine(ImVec2(xc, p0.y - 2), ImVec2(xc, p0.y + h + 2), IM_COL32(255, 255, 255, 255), 2.0f);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("frames: green taught, orange skipped, grey untaught; click or drag to jump");
}

void TeachPanel::drawNavigator() {
  const int n = session_->frames();
  const TeachFrameStatus st = session_->status(frame_);
  ImGui::Separator();
  ImGui::Text("Frame %d / %d (file frame %d)  %s", frame_, n - 1, session_->clip().frame[size_t(frame_)],
              st == TeachFrameStatus::kTaught ? "[taught]" : st == TeachFrameStatus::kSkipped ? "[skipped]" : "");
  if (st == TeachFrameStatus::kSkipped) ImGui::TextDisabled("skipped: %s", session_->skipReason(frame_).c_str());
  ImGui::Text("taught %d, skipped %d, next untaught %d", session_->taughtCount(),
              [&] {
                int k = 0;
                for (int i = 0; i < n; ++i) k += session_->status(i) == TeachFrameStatus::kSkipped;
                return k;
              }(),
              session_->firstUntaught());
  drawScrubber();
  if (ImGui::Button("< Prev")) wb_.enqueue([this] { previous(); });
  remember("prev");
  ImGui::SameLine();
  if (ImGui::Button("Next >")) wb_.enqueue([this] { next(); });
  remember("next");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputInt("##jump", &jump_to_, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue))
    wb_.enqueue([this, f = jump_to_] { jump(f); });
  ImGui::SameLine();
  if (ImGui::Button("Jump")) wb_.enqueue([this, f = jump_to_] { jump(f); });
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.18f, 0.55f, 0.25f, 1.0f));
  if (ImGui::Button("Confirm (Enter)")) wb_.enqueue([this] { confirm(); });
  ImGui::PopStyleColor();
  remember("confirm");
  ImGui::SameLine();
  if (ImGui::Button("Skip (Space)")) {
    const std::string reason = reason_buf_;
    wb_.enqueue([this, reason] { skip(reason); });
  }
  remember("skip");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##reason", reason_buf_, sizeof reason_buf_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("why the frame is skipped (kept in the journal)");
  ImGui::BeginDisabled(!session_->canUndo());
  if (ImGui::Button("Undo (Ctrl+Z)")) wb_.enqueue([this] { undo(); });
  ImGui::EndDisabled();
  remember("undo");
  ImGui::SameLine();
  ImGui::Checkbox("auto-advance", &auto_advance_);
  int sp = int(start_pose_);
  ImGui::SetNextItemWidth(-110);
  if (ImGui::Combo("start pose", &sp, "policy prediction\0previous taught pose\0previous pose, nudged\0"))
    start_pose_ = StartPose(sp);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("what an untaught frame starts from: psi_r(pi(z_s)); the last taught pose; or the last "
                      "taught pose moved by the policy's change between the frames");
}

void TeachPanel::drawPosing() {
  ImGui::Separator();
  // the numbers the teacher steers by, live while dragging
  ImGui::Text("L_p2 of the pose on screen: %.3f", live_lp2_);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("sum_i exp(-2 delta_i)/4 over the four arm segments (TeachMe, n.d., eq. 1-2): 1 = parallel to the skeleton");
  ImGui::Text("L_p3 of the policy's prediction: %.3f", live_lp3_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("exp(-2 ||psi_r(pi(z_s)) - x||) against the pose on screen (eq. 4)");
  for (int s = 0; s < kArmSegmentCount; ++s) {
    if (s) ImGui::SameLine();
    ImGui::ColorButton(kArmSegmentNames[size_t(s)],
                       ImVec4(kArmSegmentColors[size_t(s)][0], kArmSegmentColors[size_t(s)][1],
                              kArmSegmentColors[size_t(s)][2], 1.0f),
                       ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
    ImGui::SameLine();
    ImGui::TextUnformatted(kArmSegmentNames[size_t(s)]);
  }
  if (ImGui::Button("Mirror L -> R")) wb_.enqueue([this] { mirror(true); });
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("the right arm takes the left arm's pose, mirrored");
  remember("mirror_l2r");
  ImGui::SameLine();
  if (ImGui::Button("Mirror R -> L")) wb_.enqueue([this] { mirror(false); });
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("the left arm takes the right arm's pose, mirrored");
  remember("mirror_r2l");
  ImGui::SameLine();
  if (ImGui::Button("Prediction")) wb_.enqueue([this] { setArmPose(prediction_); });
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("put the arms at the policy's prediction");
  // joint sliders (the robot panel has them too): the wrist yaws live here
  const Eigen::VectorXd q = armPose();
  if (ImGui::TreeNode("Arm joints")) {
    for (int k = 0; k < kNaoArmJointCount; ++k) {
      float v = float(q[k]);
      ImGui::SetNextItemWidth(-130);
      if (ImGui::SliderFloat(kNaoArmJointNames[size_t(k)], &v, float(kin_->lower()[k]), float(kin_->upper()[k]), "%.3f")) {
        wb_.enqueue([this, k, v] {
          Eigen::VectorXd qq = armPose();
          qq[k] = v;
          setArmPose(qq);
        });
      }
    }
    ImGui::TreePop();
  }
  ImGui::Checkbox("pause the simulation while teaching", &pause_while_teaching_);
  ImGui::Checkbox("skeleton over the robot too", &overlay_skeleton_);
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled("Drag a link to pose it (IK). Alt+drag sideways or the wheel while holding a link twists "
                      "it (forearm or hand: wrist yaw; upper arm: elbow yaw).");
  ImGui::PopTextWrapPos();
}

void TeachPanel::drawUpdates() {
  ImGui::Separator();
  const TeachingSession& t = session_->teaching();
  if (session_->updating())
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "policy update running... (keep teaching)");
  else
    ImGui::Text("next update in %d frames", std::max(0, session_->options().update_every - t.waitingFrames()));
  ImGui::SameLine();
  if (ImGui::Button("Update now")) wb_.enqueue([this] { updateNow(); });
  remember("update_now");
  const std::vector<TeachCurvePoint>& curve = session_->curve();
  std::vector<float> lp2, lp3;
  for (const TeachCurvePoint& p : curve) {
    lp2.push_back(std::isfinite(p.eval_L_p2) ? float(p.eval_L_p2) : 0.0f);
    lp3.push_back(std::isfinite(p.taught_L_p3) ? float(p.taught_L_p3) : 0.0f);
  }
  if (curve.size() > 1) {
    PlotMulti("##curve", {&lp2, &lp3}, 90.0f);
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(kPlotColours[0]), "avg L_p2 (evaluation set)");
    ImGui::SameLine();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(kPlotColours[1]), "avg L_p3 (taught frames)");
  }
  if (ImGui::BeginTable("##updates", 4, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame)) {
    ImGui::TableSetupColumn("update");
    ImGui::TableSetupColumn("taught");
    ImGui::TableSetupColumn("L_p2 eval");
    ImGui::TableSetupColumn("L_p3 taught");
    ImGui::TableHeadersRow();
    for (const TeachCurvePoint& p : curve) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%d", p.update);
      ImGui::TableNextColumn();
      ImGui::Text("%ld", p.taught);
      ImGui::TableNextColumn();
      if (std::isfinite(p.eval_L_p2)) ImGui::Text("%.4f", p.eval_L_p2); else ImGui::TextDisabled("-");
      ImGui::TableNextColumn();
      if (std::isfinite(p.taught_L_p3)) ImGui::Text("%.4f", p.taught_L_p3); else ImGui::TextDisabled("-");
    }
    ImGui::EndTable();
  }
}

void TeachPanel::drawSkeleton() {
  Simulation* sim = wb_.simulation();
  if (!sim || robot_ < 0 || !kin_) return;
  const SimRobot& r = sim->robot(robot_);
  const int torso = r.model.linkIndex("torso");
  const Eigen::Isometry3d torso_pose = sim->world().linkPose(r.world_index, torso < 0 ? 0 : torso);
  const SkeletonJoints& sk = session_->skeleton(frame_);
  DrawList& out = wb_.overlay();
  MeshLibrary* meshes = &sim->scene().meshes();
  SkeletonDrawOptions beside = SkeletonBesideRobot(sk, torso_pose, 0.196, Eigen::Vector3d(0, kSkeletonOffsetY, 0));
  beside.marker_radius_m = 0.01;
  AppendSkeletonDraw(sk, beside, out, meshes);
  if (overlay_skeleton_) {
    SkeletonDrawOptions o = SkeletonBesideRobot(sk, torso_pose, 0.196, Eigen::Vector3d::Zero());
    o.overlay = true;
    AppendSkeletonDraw(sk, o, out);
  }
  // the robot's own four segments in the same colours
  std::array<std::array<Eigen::Vector3d, 2>, kArmSegmentCount> pts;
  kin_->armPoints(armPose(), pts);
  const Eigen::Isometry3d base = sim->world().linkPose(r.world_index, 0);
  for (int s = 0; s < kArmSegmentCount; ++s) {
    DrawLine l;
    l.a = (base * pts[size_t(s)][0]).cast<float>();
    l.b = (base * pts[size_t(s)][1]).cast<float>();
    l.color = kArmSegmentColors[size_t(s)];
    out.overlay_lines.push_back(l);
  }
}

std::unique_ptr<Panel> MakeTeachPanel(Workbench& workbench) { return std::make_unique<TeachPanel>(workbench); }

}  // namespace tb
