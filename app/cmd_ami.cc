// `teachbench ami fit|dtw|adapt|generate|table|sodtw|fuzzy`: adaptive motion imitation
// from the command line (workflow C). The work is in engine/workflows/ami/ami_cli.h.
#include <cstdio>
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
  auto* ami = app.add_subcommand("ami", "Adaptive motion imitation: Fourier fit, DTW, factor adaptation (workflow C)");
  ami->require_subcommand(1);

  auto fit = std::make_shared<AmiFitCliOptions>();
  auto* f = ami->add_subcommand("fit", "Fit a Fourier series (seed 000 eq. 1) to one joint of a recording");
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
  a->add_option("--default", adapt->default_path, "Robot's default motion: CSV (t, joints) or Fourier JSON")->required();
  a->add_option("--person", adapt->person_path, "Person's recording CSV")->required();
  a->add_option("--joint", adapt->joint, "Joint column (default: the person's widest)");
  a->add_option("--method", adapt->method, "fast (no training) | ddpg")->capture_default_str();
  a->add_option("--episodes", adapt->settings.episodes, "DDPG episodes")->capture_default_str();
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

  auto gen = std::make_shared<AmiGenerateCliOptions>();
  auto* g = ami->add_subcommand("generate", "Write the generated default hammering motion and 24 subjects (CSV)");
  g->add_option("--out", gen->out_dir, "Folder to write into")->required();
  g->add_option("--seed", gen->seed, "Generator seed")->capture_default_str();
  reg.add(g, [gen] { return Print(RunAmiGenerate(*gen)); });

  auto table = std::make_shared<AmiTableCliOptions>();
  auto table_range = std::make_shared<RangeOptions>();
  auto* t = ami->add_subcommand("table", "Seed 000 Tables 3-4 on the generated subjects, the paper's numbers beside ours");
  t->add_option("--group", table->group, "slow | fast | weighted")->required();
  t->add_option("--method", table->method, "fast | ddpg")->capture_default_str();
  t->add_option("--episodes", table->settings.episodes, "DDPG episodes")->capture_default_str();
  t->add_option("--seed", table->settings.seed, "DDPG seed")->capture_default_str();
  t->add_option("--dir", table->dir, "Folder with subjects.json (default: the bundled assets/ami)");
  t->add_option("--cost", table->cost, "DTW local cost: abs | squared")->capture_default_str();
  table_range->add(t);
  t->add_flag("--json", table->json, "Print one JSON object");
  auto so = std::make_shared<AmiSodtwCliOptions>();
  auto* sd = ami->add_subcommand("sodtw", "Segment online DTW of a person against a reference, per person cycle (seed 001)");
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

  reg.add(t, [table, table_range] {
    table_range->apply(table->range);
    if (table->dir.empty()) table->dir = AssetsDir() + "/ami";
    return Print(RunAmiTable(*table));
  });
}

}  // namespace tb
