// `teachbench ami fit|dtw|adapt|replay|generate|table|sodtw|fuzzy`: adaptive motion imitation
// from the command line (the AMI workflow). The work is in engine/workflows/ami/ami_cli.h.
#include <cstdio>
#include <unistd.h>
#include <memory>
#include <string>

#include "app/command.h"
#include "engine/core/error.h"
#include "engine/motion/dmp_cli.h"
#include "engine/scene/scene.h"
#include "engine/workflows/ami/ami_cli.h"

namespace tb {
namespace {

int Print(const std::string& text) {
  std::printf("%s\n", text.c_str());
  return 0;
}

// --alpha-range lo,hi and --w-range lo,hi into a SafeRange.
struct RangeOptions {
  std::string alpha, w;
  void add(CLI::App* c) {
    c->add_option("--alpha-range", alpha, "Safe range of the shape factor, lo,hi (default 0.2,2)");
    c->add_option("--w-range", w, "Safe range of the speed factor in rad/sample, lo,hi (default 0.02,0.5)");
  }
  void apply(SafeRange& r) const {
    if (!alpha.empty()) {
      const Eigen::VectorXd v = ParseVectorOption(alpha, 2, "--alpha-range", "lo,hi");
      r.alpha_min = v[0];
      r.alpha_max = v[1];
    }
    if (!w.empty()) {
      const Eigen::VectorXd v = ParseVectorOption(w, 2, "--w-range", "lo,hi");
      r.w_min = v[0];
      r.w_max = v[1];
    }
  }
};

}  // namespace

void RegisterAmiCommands(CLI::App& app, CommandRegistry& reg) {
  auto* ami = app.add_subcommand("ami", "Adaptive motion imitation: Fourier fit, DTW, factor adaptation (the AMI workflow)");
  ami->require_subcommand(1);

  auto fit = std::make_shared<AmiFitCliOptions>();
  auto* f = ami->add_subcommand("fit", "Fit a Fourier series (Taghavi et al., n.d., eq. 1) to one joint of a recording");
  f->add_option("REC", fit->recording, "Recording CSV: t (s), one column per joint (rad), 22 ms samples")->required();
  f->add_option("--joint", fit->joint, "Joint column (default: the one with the largest range)");
  f->add_option("--harmonics", fit->harmonics, "Number of harmonics (default: chosen by the residual)");
  f->add_option("--out", fit->out, "Write the fit as a Fourier description (JSON)");
  f->add_flag("--json", fit->json, "Print one JSON object");
  reg.add(f, [fit] { return Print(RunAmiFit(*fit)); });

  auto dtw = std::make_shared<AmiDtwCliOptions>();
  auto* d = ami->add_subcommand("dtw", "DTW cost between two sequences (CSV, one column each or --column)");
  d->add_option("A", dtw->a, "First CSV")->required();
  d->add_option("B", dtw->b, "Second CSV")->required();
  d->add_option("--column", dtw->column, "Column(s) to compare, comma-separated (Euclidean norm per sample)");
  d->add_option("--cost", dtw->cost, "abs (sum of |x-y|) | squared (sqrt of the sum of (x-y)^2)")->capture_default_str();
  d->add_option("--window", dtw->window, "Sakoe-Chiba window: |i - j| <= W (default: none)");
  d->add_flag("--json", dtw->json, "Print one JSON object");
  reg.add(d, [dtw] { return Print(RunAmiDtw(*dtw)); });

  auto adapt = std::make_shared<AmiAdaptCliOptions>();
  auto adapt_range = std::make_shared<RangeOptions>();
  auto* a = ami->add_subcommand("adapt", "Adapt the default motion's shape and speed factors to a person (eq. 2)");
  a->add_option("--default", adapt->default_path, "Robot's default motion: CSV (t, joints), Fourier JSON or .skeleton")->required();
  a->add_option("--person", adapt->person_path, "Person's recording: CSV, or an NTU .skeleton clip (retargeted onto --scene's robot)")->required();
  a->add_option("--scene", adapt->scene, "Scene whose workflow robot a .skeleton input is retargeted onto")->capture_default_str();
  a->add_option("--person-arm", adapt->person_arm, "The skeleton's arm: right | left (default: the robot arm's side)");
  a->add_option("--skeleton-trim", adapt->skeleton_trim_s, "Seconds dropped at each end of a .skeleton clip (its rest ramps)");
  a->add_option("--joint", adapt->joint, "Joint column (default: the person's widest)");
  a->add_option("--method", adapt->method, "fast (no training) | ddpg")->capture_default_str();
  a->add_option("--episodes", adapt->settings.episodes, "DDPG episodes (Taghavi et al., n.d., trains 3000)")->capture_default_str();
  a->add_option("--seed", adapt->settings.seed, "DDPG seed")->capture_default_str();
  a->add_option("--mode", adapt->mode, "adaptive | instructor")->capture_default_str();
  a->add_option("--rule", adapt->rule_path, "Instructor rule JSON (teachbench-ami-instructor)");
  a->add_option("--cost", adapt->cost, "DTW local cost of the quality figure: abs | squared")->capture_default_str();
  a->add_option("--harmonics", adapt->harmonics, "Harmonics of the default's fit (default: chosen)");
  adapt_range->add(a);
  a->add_flag("--json", adapt->json, "Print one JSON object");
  a->add_option("--out", adapt->out_dir, "Write adapted.csv, adapted.json (Fourier) and result.json into this folder");
  reg.add(a, [adapt, adapt_range] {
    adapt_range->apply(adapt->range);
    return Print(RunAmiAdapt(*adapt));
  });

  auto rep = std::make_shared<AmiReplayCliOptions>();
  auto rep_range = std::make_shared<RangeOptions>();
  auto* rp = ami->add_subcommand("replay", "Replay adapted motions on a robot in the physics scene with the R_m rule (Taghavi et al., n.d., IV)");
  rp->add_option("--scene", rep->scene, "Scene (its workflow block names the robot and joint)")->capture_default_str();
  rp->add_option("--default", rep->default_path, "Robot's default motion: CSV, Fourier JSON or .skeleton")->required();
  rp->add_option("--person", rep->person_path, "Person's recording: CSV or .skeleton")->required();
  rp->add_option("--joint", rep->joint, "Column of the files (default: the scene's joint, else the person's widest)");
  rp->add_option("--method", rep->method, "ddpg | fast (each new window of the person's samples is an episode)")
      ->capture_default_str();
  rp->add_option("--r-m", rep->r_m, "Initial R_m (episodic reward, rad; the paper tried -100 and -35)")->capture_default_str();
  rp->add_option("--seconds", rep->seconds, "Simulated seconds")->capture_default_str();
  rp->add_option("--episodes-per-second", rep->episodes_per_second, "DDPG episodes per simulated second")->capture_default_str();
  rp->add_option("--window", rep->window_samples, "fast: samples per episode (0: one default cycle)")->capture_default_str();
  rp->add_option("--blend", rep->blend_s, "A switch's ramp of alpha and w' (s)")->capture_default_str();
  rp->add_option("--seed", rep->seed, "DDPG seed")->capture_default_str();
  rp->add_option("--harmonics", rep->harmonics, "Harmonics of the default's fit (default: chosen)");
  rp->add_option("--person-arm", rep->person_arm, ".skeleton inputs: right | left (default: the robot arm's side)");
  rp->add_option("--skeleton-trim", rep->skeleton_trim_s, "Seconds dropped at each end of a .skeleton clip (its rest ramps)");
  rep_range->add(rp);
  rp->add_flag("--json", rep->json, "Print one JSON object");
  rp->add_option("--out", rep->recording_dir, "Record the run into this folder (a recording)");
  rp->add_flag("--overwrite", rep->overwrite_recording, "Replace an existing --out folder");
  reg.add(rp, [rep, rep_range] {
    rep_range->apply(rep->range);
    return Print(RunAmiReplayCli(*rep));
  });

  auto gen = std::make_shared<AmiGenerateCliOptions>();
  auto* g = ami->add_subcommand("generate", "Write the generated default hammering motion and 24 subjects (CSV)");
  g->add_option("--out", gen->out_dir, "Folder to write into")->required();
  g->add_option("--seed", gen->seed, "Generator seed")->capture_default_str();
  reg.add(g, [gen] { return Print(RunAmiGenerate(*gen)); });

  auto table = std::make_shared<AmiTableCliOptions>();
  auto table_range = std::make_shared<RangeOptions>();
  auto* t = ami->add_subcommand("table", "Taghavi et al., n.d., Tables 3-4 on the generated subjects, the paper's numbers beside ours");
  t->add_option("--group", table->group, "slow | fast | weighted")->required();
  t->add_option("--method", table->method, "fast | ddpg")->capture_default_str();
  t->add_option("--episodes", table->settings.episodes, "DDPG episodes")->capture_default_str();
  t->add_option("--seed", table->settings.seed, "DDPG seed")->capture_default_str();
  t->add_option("--dir", table->dir, "Folder with subjects.json (default: the bundled assets/ami)");
  t->add_option("--cost", table->cost, "DTW local cost: abs | squared")->capture_default_str();
  table_range->add(t);
  t->add_flag("--json", table->json, "Print one JSON object");
  auto so = std::make_shared<AmiSodtwCliOptions>();
  auto* sd = ami->add_subcommand("sodtw", "Segment online DTW of a person against a reference, per person cycle (Multi-Joint AMI, n.d.)");
  sd->add_option("REF", so->reference, "Reference CSV (t, joints): its first cycle is the reference segment")->required();
  sd->add_option("PERSON", so->person, "Person's recording CSV")->required();
  sd->add_option("--joints", so->joints, "Joints, comma-separated (default: all in both)");
  sd->add_option("--weights", so->weights, "range (each joint's share of the reference's range) | k1,k2,..")
      ->capture_default_str();
  sd->add_option("--threshold", so->threshold, "With --weights range: joints under this share are left out")
      ->capture_default_str();
  sd->add_option("--cost", so->cost, "Local cost: abs | squared")->capture_default_str();
  sd->add_flag("--json", so->json, "Print one JSON object");
  reg.add(sd, [so] { return Print(RunAmiSodtw(*so)); });

  auto fz = std::make_shared<AmiFuzzyCliOptions>();
  auto* fu = ami->add_subcommand("fuzzy", "Amplitude and frequency factors from a SODTW cost and a range (Mamdani rules)");
  fu->add_option("--cost", fz->cost, "SODTW cost (the rules divide it by the class average)")->required();
  fu->add_option("--range", fz->range, "Person's range of motion relative to the reference's (1 = same)")->required();
  fu->add_option("--rules", fz->rules, "Rule base JSON (default: the bundled assets/ami/fuzzy_rules.json)");
  fu->add_flag("--json", fz->json, "Print one JSON object");
  reg.add(fu, [fz] {
    if (fz->rules.empty()) fz->rules = AssetsDir() + "/ami/fuzzy_rules.json";
    return Print(RunAmiFuzzy(*fz));
  });

  // Multi-Joint AMI's GRU reference generator on the generated fist-bump subjects
  auto* gru = ami->add_subcommand("gru", "The Multi-Joint AMI paper's GRU reference generator (5 GRU + 5 dense layers) on the generated fist bump");
  gru->require_subcommand(1);
  auto gt = std::make_shared<AmiGruTrainCliOptions>();
  auto* gtr = gru->add_subcommand("train", "Train on the generated fist-bump subjects (Fig. 7 resampling), a progress bar on stderr");
  gtr->add_option("--out", gt->out, "Model path without extension: writes MODEL.pt, MODEL.json, MODEL.generator.json")->required();
  gtr->add_option("--subjects", gt->subjects, "Training subjects: 1-10 | 1,3,5 | all")->capture_default_str();
  gtr->add_option("--epochs", gt->epochs, "Passes over the training set")->capture_default_str();
  gtr->add_option("--batch", gt->batch, "Sequences per Adam step")->capture_default_str();
  gtr->add_option("--lr", gt->lr, "Adam learning rate")->capture_default_str();
  gtr->add_option("--lr-schedule", gt->lr_schedule, "Learning rate per epoch: cosine (lr down to lr x 0.02) | constant | step")
      ->capture_default_str();
  gtr->add_option("--hidden", gt->hidden, "Units per GRU and dense layer")->capture_default_str();
  gtr->add_option("--input-noise", gt->input_noise,
                  "Gaussian noise on the standardised inputs but w while training (a regulariser; 0: none)")
      ->capture_default_str();
  gtr->add_option("--seed", gt->seed, "Seed (weights and batch order)")->capture_default_str();
  auto gt_quiet = std::make_shared<bool>(false);
  gtr->add_flag("--quiet,-q", *gt_quiet, "No progress bar");
  gtr->add_flag("--json", gt->json, "Print one JSON object");
  reg.add(gtr, [gt, gt_quiet] {
    const bool tty = ::isatty(STDERR_FILENO) == 1;
    const std::string text = RunAmiGruTrain(*gt, [&](int e, int n, double loss) {
      if (*gt_quiet) return;
      constexpr int kWidth = 30;
      char bar[kWidth + 1];
      for (int i = 0; i < kWidth; ++i) bar[i] = i < e * kWidth / n ? '#' : '.';
      bar[kWidth] = 0;
      // a terminal redraws in place; a log gets a line per tenth
      if (tty) std::fprintf(stderr, "\r[%s] epoch %d/%d loss %.4f", bar, e, n, loss);
      else if (e == n || e % std::max(1, n / 10) == 0) std::fprintf(stderr, "[%s] epoch %d/%d loss %.4f\n", bar, e, n, loss);
      if (tty && e == n) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    });
    return Print(text);
  });
  auto gg = std::make_shared<AmiGruGenerateCliOptions>();
  auto* ggn = gru->add_subcommand("generate", "Generate a reference (180 samples) from a recording's or given inputs");
  ggn->add_option("--model", gg->model, "Model path without extension (from ami gru train)")->required();
  ggn->add_option("--inputs", gg->inputs, "A recording CSV (its Fourier inputs are computed) or the input vector v1,v2,..")->required();
  ggn->add_option("--out", gg->out, "Reference CSV to write (t, one column per joint)")->required();
  ggn->add_option("--amplitude", gg->amplitude, "Amplitude factor on the inputs (the fuzzy engine's)")->capture_default_str();
  ggn->add_option("--frequency", gg->frequency, "Frequency factor on the inputs (the fuzzy engine's)")->capture_default_str();
  ggn->add_option("--samples", gg->samples, "Samples to generate (22 ms each)")->capture_default_str();
  ggn->add_flag("--json", gg->json, "Print one JSON object");
  reg.add(ggn, [gg] { return Print(RunAmiGruGenerate(*gg)); });
  auto gtab = std::make_shared<AmiGruTableCliOptions>();
  auto* gtb = gru->add_subcommand("table", "Multi-Joint AMI, n.d., Table III: RMSE per variation on the test subjects, the paper's beside");
  gtb->add_option("--model", gtab->model, "Model path without extension")->required();
  gtb->add_option("--subjects", gtab->subjects, "Test subjects")->capture_default_str();
  gtb->add_flag("--json", gtab->json, "Print one JSON object");
  reg.add(gtb, [gtab] { return Print(RunAmiGruTable(*gtab)); });
  auto costs = std::make_shared<AmiCostsCliOptions>();
  auto* cst = ami->add_subcommand("costs", "Multi-Joint AMI, n.d., Table II: multi-joint SODTW costs per speed mode on the generated fist bump");
  cst->add_option("--seed", costs->seed, "Generator seed")->capture_default_str();
  cst->add_flag("--json", costs->json, "Print one JSON object");
  reg.add(cst, [costs] { return Print(RunAmiCosts(*costs)); });

  auto mj = std::make_shared<AmiMultiJointCliOptions>();
  auto mj_ranges = std::make_shared<std::pair<std::string, std::string>>();  // amplitude, frequency lo,hi
  auto* mjc = ami->add_subcommand("multijoint", "The Multi-Joint AMI paper's loop on a robot: SODTW -> fuzzy factors -> GRU reference, replayed");
  mjc->add_option("--scene", mj->scene, "Scene (its workflow robot has the model's joints)")->capture_default_str();
  mjc->add_option("--model", mj->model, "GRU generator (from ami gru train), without extension (default: the bundled assets/ami/models/fist_bump)");
  mjc->add_option("--person", mj->person_path, "Person's recording: CSV with the model's joints, or .skeleton")->required();
  mjc->add_option("--default", mj->default_path, "The robot's start motion (CSV; default: the generated normal fist bump)");
  mjc->add_option("--rules", mj->rules_path, "Fuzzy rules JSON (default: the bundled assets/ami/fuzzy_rules.json)");
  mjc->add_option("--class-average", mj->class_average, "The cost the rules' scale stands for (0: the generated normal class's)")
      ->capture_default_str();
  mjc->add_option("--patience", mj->patience, "Person cycles per fuzzy step")->capture_default_str();
  mjc->add_option("--amplitude-range", mj_ranges->first, "Bounds of the compounded amplitude factor, lo,hi (default 0.5,1.6)");
  mjc->add_option("--frequency-range", mj_ranges->second, "Bounds of the compounded frequency factor, lo,hi (default 0.5,1.6)");
  mjc->add_option("--seconds", mj->seconds, "Simulated seconds (0: the person's length)")->capture_default_str();
  mjc->add_option("--person-arm", mj->person_arm, ".skeleton inputs: right | left");
  mjc->add_option("--skeleton-trim", mj->skeleton_trim_s, "Seconds dropped at each end of a .skeleton clip");
  mjc->add_flag("--json", mj->json, "Print one JSON object");
  mjc->add_option("--out", mj->recording_dir, "Record the run into this folder (a recording)");
  mjc->add_flag("--overwrite", mj->overwrite_recording, "Replace an existing --out folder");
  reg.add(mjc, [mj, mj_ranges] {
    if (mj->model.empty()) mj->model = AssetsDir() + "/ami/models/fist_bump";
    if (!mj_ranges->first.empty()) {
      const Eigen::VectorXd v = ParseVectorOption(mj_ranges->first, 2, "--amplitude-range", "lo,hi");
      mj->amplitude_min = v[0];
      mj->amplitude_max = v[1];
    }
    if (!mj_ranges->second.empty()) {
      const Eigen::VectorXd v = ParseVectorOption(mj_ranges->second, 2, "--frequency-range", "lo,hi");
      mj->frequency_min = v[0];
      mj->frequency_max = v[1];
    }
    return Print(RunAmiMultiJointCli(*mj));
  });
  auto fb = std::make_shared<AmiFistBumpCliOptions>();
  auto* fbc = ami->add_subcommand("fist-bump", "Write the generated fist-bump references and 15 subjects (CSV, Multi-Joint AMI, n.d.)");
  fbc->add_option("--out", fb->out_dir, "Folder to write into")->required();
  fbc->add_option("--seed", fb->seed, "Generator seed")->capture_default_str();
  reg.add(fbc, [fb] { return Print(RunAmiFistBump(*fb)); });

  reg.add(t, [table, table_range] {
    table_range->apply(table->range);
    if (table->dir.empty()) table->dir = AssetsDir() + "/ami";
    return Print(RunAmiTable(*table));
  });
}

}  // namespace tb
