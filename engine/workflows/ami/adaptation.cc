#include "engine/workflows/ami/adaptation.h"

#include <cmath>

#include "engine/core/error.h"

namespace tb {
namespace {

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

}  // namespace

AdaptationQuality MeasureAdaptation(const Eigen::Ref<const Eigen::VectorXd>& person,
                                    const Eigen::Ref<const Eigen::VectorXd>& default_samples,
                                    const FourierSeries& series, Factors f, DtwCost cost,
                                    const std::string& person_source) {
  AdaptationQuality q;
  q.cost = cost;
  q.cycle_samples = series.cycleSamples();
  const int L = q.cycle_samples;
  if (person.size() < L) {
    ThrowUserError(person_source, "",
                   std::to_string(person.size()) + " samples are shorter than one default cycle (" +
                       std::to_string(L) + " samples); record at least one cycle");
  }
  const Eigen::VectorXd def = default_samples.size() >= L ? Eigen::VectorXd(default_samples.head(L))
                                                          : SampleFourier(series, L);
  const Eigen::VectorXd adapted = SampleAdapted(series, f.alpha, f.w, L);
  DtwWorkspace ws;
  DtwOptions o;
  o.cost = cost;
  q.dtw_default = Dtw(person.head(L).data(), L, def.data(), L, o, ws);
  q.dtw_adapted = Dtw(person.head(L).data(), L, adapted.data(), L, o, ws);
  q.decrease_percent = q.dtw_default > 0.0 ? 100.0 * (q.dtw_default - q.dtw_adapted) / q.dtw_default : 0.0;
  return q;
}

AdaptationInput PrepareAdaptation(const DefaultMotion& dm, const JointRecording& person, const std::string& joint,
                                  int harmonics) {
  AdaptationInput in;
  in.default_source = dm.samples.source;
  in.person_source = person.source;
  in.notes = dm.samples.notes;
  for (const std::string& n : person.notes) in.notes.push_back(person.source + ": " + n);
  const JointRecording& def = dm.samples;
  int pc = -1, dc = -1;
  if (!joint.empty()) {
    pc = person.resolveJoint(joint);
    dc = def.resolveJoint(joint);
  } else {
    pc = person.widestColumn();
    dc = def.column(person.joints[static_cast<size_t>(pc)]);
    if (dc < 0) {
      if (person.joints.size() == 1 && def.joints.size() == 1) {
        dc = 0;
        in.notes.push_back("paired the person's '" + person.joints[0] + "' with the default's '" + def.joints[0] + "'");
      } else {
        ThrowUserError(def.source, "--joint",
                       "no column '" + person.joints[static_cast<size_t>(pc)] +
                           "' (the person's widest joint); columns: " + Join(def.joints) + "; choose one with --joint");
      }
    }
  }
  in.joint = person.joints[static_cast<size_t>(pc)];
  in.person = person.angles.col(pc);
  in.default_samples = def.angles.col(dc);
  if (dm.fourier) {
    in.default_series = dm.fourier->joints[static_cast<size_t>(dc)].series;
  } else {
    FourierFitOptions fo;
    fo.harmonics = harmonics;
    const FourierFit fit = FitFourier(in.default_samples, fo, def.source + ": column '" + def.joints[static_cast<size_t>(dc)] + "'");
    in.default_series = fit.series;
    in.default_fit_rms = fit.rms_residual;
  }
  if (in.person.size() < 8) {
    ThrowUserError(person.source, "", std::to_string(in.person.size()) + " samples are too few to adapt to");
  }
  return in;
}

FourierSeries AdaptedSeries(const FourierSeries& s, Factors f) {
  FourierSeries out = s;
  out.w = f.w;
  out.a = s.a * f.alpha;
  out.b = s.b * f.alpha;
  return out;
}

AdaptationResult Adapt(const AdaptationInput& in, FactorEstimator& estimator, const SafeRange& range, DtwCost cost,
                       const InstructorRule* rule) {
  AdaptationResult r;
  r.default_factors = {1.0, in.default_series.w};
  r.estimate = estimator.estimate(in.default_series, in.person, range);
  const Factors person{r.estimate.alpha, r.estimate.w};
  r.quality = MeasureAdaptation(in.person, in.default_samples, in.default_series, person, cost, in.person_source);
  if (rule) {
    InstructorOutcome o;
    o.rule = *rule;
    InstructorMode mode(*rule, person, r.default_factors, range);
    o.start = mode.factors();
    const double def_range = in.default_samples.maxCoeff() - in.default_samples.minCoeff();
    // Walk the recording one default cycle at a time: each cycle of the
    // person against what the robot plays at the current level over the same
    // samples (abs cost, as the rule is defined), then the rule decides.
    const int L = r.quality.cycle_samples;
    DtwWorkspace ws;
    for (int c = 0; (c + 1) * L <= in.person.size(); ++c) {
      const Factors f = mode.factors();
      Eigen::VectorXd robot(L);
      for (int i = 0; i < L; ++i) robot[i] = in.default_series.adaptedValue(c * L + i, f.alpha, f.w);
      const double cost_c = Dtw(in.person.data() + c * L, L, robot.data(), L, DtwOptions{}, ws);
      InstructorAssessment a;
      a.cycle = c;
      a.start_sample = c * L;
      a.played = f;
      a.normalised_cost = NormalisedCycleCost(cost_c, L, def_range);
      a.decision = mode.assess(a.normalised_cost);
      a.level_after = mode.level();
      o.assessments.push_back(a);
    }
    o.level = mode.level();
    o.next = mode.factors();
    for (double l = 0.0; l <= rule->max_level + 1e-9; l += rule->step) o.levels.emplace_back(l, mode.factorsAt(l));
    r.instructor = o;
  }
  return r;
}

}  // namespace tb
