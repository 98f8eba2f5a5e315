// One adaptation of Taghavi et al., n.d.: the default motion's Fourier series, a person's
// sequence for the same joint, the factors {alpha, w'} from an estimator, and
// the paper's quality figure: DTW over one default cycle (round(2 pi / w)
// samples) between the person and the default motion, and between the person
// and the adapted motion, with the % decrease between them (Tables 3 and 4).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/motion/dtw.h"
#include "engine/motion/fourier.h"
#include "engine/workflows/ami/estimator.h"
#include "engine/workflows/ami/instructor.h"
#include "engine/workflows/ami/joint_recording.h"

namespace tb {

struct AdaptationQuality {
  int cycle_samples = 0;  // round(2 pi / w_default)
  DtwCost cost = DtwCost::kAbs;
  double dtw_default = 0.0;       // person vs default, first cycle_samples samples
  double dtw_adapted = 0.0;       // person vs F_m(0 .. cycle_samples-1)
  double decrease_percent = 0.0;  // 100 (dtw_default - dtw_adapted) / dtw_default
};

// `default_samples` may be shorter than a cycle: F(i) of the series is used then.
// Throws UserError naming `person_source` when the person has fewer samples
// than one default cycle.
AdaptationQuality MeasureAdaptation(const Eigen::Ref<const Eigen::VectorXd>& person,
                                    const Eigen::Ref<const Eigen::VectorXd>& default_samples,
                                    const FourierSeries& default_series, Factors factors, DtwCost cost,
                                    const std::string& person_source);

// The data an adaptation works on, for one joint.
struct AdaptationInput {
  std::string joint;
  FourierSeries default_series;     // from the Fourier file, or fitted to the default's samples
  double default_fit_rms = 0.0;     // rms residual of that fit (0 for a Fourier file)
  Eigen::VectorXd default_samples;  // the default motion as given
  Eigen::VectorXd person;
  std::string default_source, person_source;
  std::vector<std::string> notes;  // loader notes (resampling) and joint choice
};

// Picks the joint (`joint`, else the person's widest column, which the
// default must also have; two one-joint files pair whatever their names) and
// the default's series. Throws UserError naming the file without the column.
AdaptationInput PrepareAdaptation(const DefaultMotion& default_motion, const JointRecording& person,
                                  const std::string& joint, int harmonics = 0);

// One assessed default cycle of the recording in instructor mode.
struct InstructorAssessment {
  int cycle = 0, start_sample = 0;
  Factors played;                // what the robot played over this cycle
  double normalised_cost = 0.0;  // the person against it
  InstructorDecision decision = InstructorDecision::kHold;
  double level_after = 0.0;
};

struct InstructorOutcome {
  InstructorRule rule;
  std::vector<InstructorAssessment> assessments;  // per whole default cycle of the recording
  double level = 0.0;   // after the last assessment
  Factors start, next;  // level 0 (the person's factors) and after the last assessment
  std::vector<std::pair<double, Factors>> levels;  // 0, step, .. max_level
};

struct AdaptationResult {
  FactorEstimate estimate;
  AdaptationQuality quality;
  Factors default_factors;  // alpha 1, w of the default
  std::optional<InstructorOutcome> instructor;
};

// Adaptive mode: estimate the person's factors and measure them. Instructor
// mode (`rule` given): the same estimate is the start (level 0); then the
// rule is applied to the recording one default cycle at a time, each cycle
// compared with what the robot plays at the level reached (the recording does
// not react to the changes: this shows what the rule would do).
AdaptationResult Adapt(const AdaptationInput& input, FactorEstimator& estimator, const SafeRange& range, DtwCost cost,
                       const InstructorRule* rule = nullptr);

// The adapted motion as a Fourier series: a0, alpha a_k, alpha b_k at w'.
FourierSeries AdaptedSeries(const FourierSeries& default_series, Factors f);

}  // namespace tb
