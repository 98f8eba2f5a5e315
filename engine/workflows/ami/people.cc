#include "engine/workflows/ami/people.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/workflows/ami/draws.h"

namespace tb {

const std::vector<std::string> kZenoArmJoints = {"shoulder_alpha", "shoulder_beta", "elbow_theta", "elbow_gamma"};
const char* const kHammerJoint = "elbow_gamma";

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kManifestFormat = "teachbench-ami-subjects";

using Draws = AmiDraws;

FourierSeries Series(double a0, std::vector<double> a, std::vector<double> b) {
  FourierSeries s;
  s.w = kDefaultSpeedFactor;
  s.a0 = a0;
  s.a = Eigen::Map<Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
  s.b = Eigen::Map<Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
  return s;
}

std::vector<double> Wander(Draws& d, int n) { return d.wander(n, 25.0); }

// Published per-subject % decreases (Taghavi et al., n.d., Tables 3 and 4).
constexpr double kPaperSlow[11] = {92.4, 82.6, 51.5, 65.2, 74.4, 66.3, 57.9, 89.8, 52.7, 90.4, 86.0};
constexpr double kPaperFast[6] = {72.1, 61.9, 74.5, 44.1, 69.7, 85.1};

std::string Id(const std::string& group, int number) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s_%02d", group.c_str(), number);
  return buf;
}

nlohmann::json SpecJson(const SubjectSpec& s, const std::string& file) {
  nlohmann::json j;
  j["id"] = s.id;
  j["group"] = s.group;
  j["number"] = s.number;
  j["file"] = file;
  j["alpha"] = s.alpha;
  j["w"] = s.w;
  j["alpha_end"] = s.alpha_end;
  j["w_end"] = s.w_end;
  j["noise_rad"] = s.noise_rad;
  j["tremor_rad"] = s.tremor_rad;
  j["tremor_hz"] = s.tremor_hz;
  j["lag_samples"] = s.lag_samples;
  j["seed"] = s.seed;
  if (std::isfinite(s.paper_decrease_percent)) j["paper_decrease_percent"] = s.paper_decrease_percent;
  if (!s.paper_note.empty()) j["paper_note"] = s.paper_note;
  return j;
}

}  // namespace

FourierMotion DefaultHammering() {
  FourierMotion m;
  m.sample_period_s = kAmiSamplePeriod;
  m.samples = kHammerSamples;
  // A hammer stroke: the elbow flexes and extends, the strike quicker than the
  // lift (second and third harmonics); the shoulder follows a little.
  m.joints.push_back({"shoulder_alpha", Series(0.50, {0.10, 0.015}, {0.04, 0.0})});
  m.joints.push_back({"shoulder_beta", Series(0.25, {0.02}, {0.01})});
  m.joints.push_back({"elbow_theta", Series(0.10, {0.03}, {-0.02})});
  m.joints.push_back({"elbow_gamma", Series(1.05, {0.40, 0.05, 0.012}, {0.12, -0.04, 0.008})});
  return m;
}

std::vector<SubjectSpec> GeneratedSubjectSpecs(unsigned long long seed) {
  Draws d(seed);
  std::vector<SubjectSpec> out;
  auto common = [&](SubjectSpec& s) {
    s.noise_rad = d.uniform(0.01, 0.04);
    s.tremor_rad = d.uniform(0.003, 0.015);
    s.tremor_hz = d.uniform(8.0, 12.0);  // physiological tremor band
    s.lag_samples = d.integer(2, 7);     // 44-154 ms
    s.seed = seed * 1000003ULL + out.size() + 1;
  };
  for (int k = 1; k <= 11; ++k) {
    SubjectSpec s;
    s.group = "slow";
    s.number = k;
    s.id = Id(s.group, k);
    s.alpha = d.uniform(0.85, 1.15);
    s.w = d.uniform(0.05, 0.08);
    if (k == 2) {
      s.w = 0.06;
      s.paper_note = "Fig. 5: w 0.06";
    }
    s.alpha_end = s.alpha;
    s.w_end = s.w;
    s.paper_decrease_percent = kPaperSlow[k - 1];
    common(s);
    out.push_back(s);
  }
  for (int k = 1; k <= 6; ++k) {
    SubjectSpec s;
    s.group = "fast";
    s.number = k;
    s.id = Id(s.group, k);
    s.alpha = d.uniform(0.9, 1.2);
    s.w = d.uniform(0.25, 0.33);
    if (k == 1) {
      s.alpha = 1.1;
      s.w = 0.31;
      s.paper_note = "Fig. 3: alpha 1.1, w 0.31";
    }
    s.alpha_end = s.alpha;
    s.w_end = s.w;
    s.paper_decrease_percent = kPaperFast[k - 1];
    common(s);
    out.push_back(s);
  }
  for (int k = 1; k <= 7; ++k) {
    // Asked to follow the default (alpha 1, w 0.11) with a 15-pound weight:
    // they start near it and tire, slower and smaller; "most" (Fig. 8), so one
    // of them keeps its range.
    SubjectSpec s;
    s.group = "weighted";
    s.number = k;
    s.id = Id(s.group, k);
    s.alpha = d.uniform(0.85, 1.0);
    s.w = d.uniform(0.095, 0.112);
    s.alpha_end = k == 5 ? s.alpha + d.uniform(0.0, 0.05) : s.alpha - d.uniform(0.05, 0.25);
    s.w_end = s.w - d.uniform(0.005, 0.03);
    common(s);
    out.push_back(s);
  }
  return out;
}

JointRecording GenerateSubject(const FourierMotion& def, const SubjectSpec& spec, int n) {
  Draws d(spec.seed);
  const std::vector<double> wander_w = Wander(d, n), wander_a = Wander(d, n);
  // Phase and shape at each sample of the person's own motion.
  std::vector<double> theta(static_cast<size_t>(n)), alpha(static_cast<size_t>(n));
  double th = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    theta[static_cast<size_t>(i)] = th;
    alpha[static_cast<size_t>(i)] = (spec.alpha + (spec.alpha_end - spec.alpha) * u) * (1.0 + 0.03 * wander_a[static_cast<size_t>(i)]);
    th += (spec.w + (spec.w_end - spec.w) * u) * (1.0 + 0.03 * wander_w[static_cast<size_t>(i)]);
  }
  const double tremor_w = 2.0 * kPi * spec.tremor_hz * def.sample_period_s;  // rad/sample
  const double tremor_phase = d.uniform(0.0, 2.0 * kPi);
  JointRecording rec;
  rec.source = spec.id;
  rec.sample_period_s = def.sample_period_s;
  rec.angles.resize(n, static_cast<Eigen::Index>(def.joints.size()));
  for (size_t j = 0; j < def.joints.size(); ++j) {
    rec.joints.push_back(def.joints[j].name);
    const FourierSeries& s = def.joints[j].series;
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(std::max(0, i - spec.lag_samples));
      rec.angles(i, static_cast<Eigen::Index>(j)) = s.a0 + alpha[k] * s.bracket(theta[k]);
    }
  }
  // Tremor and noise on top (each joint its own noise; the tremor shared, as
  // it shakes the whole arm).
  for (int i = 0; i < n; ++i) {
    const double tremor = spec.tremor_rad * std::sin(tremor_w * i + tremor_phase);
    for (Eigen::Index j = 0; j < rec.angles.cols(); ++j) rec.angles(i, j) += tremor + spec.noise_rad * d.normal();
  }
  return rec;
}

std::vector<std::string> WriteGeneratedSubjects(const std::string& dir, unsigned long long seed) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) ThrowUserError(dir, "", "cannot create the folder: " + ec.message());
  std::vector<std::string> written;
  const FourierMotion def = DefaultHammering();
  JointRecording def_rec;
  def_rec.joints = kZenoArmJoints;
  def_rec.angles = def.sample();
  def_rec.sample_period_s = def.sample_period_s;
  const std::string base = (fs::path(dir) / "").string();
  SaveJointRecording(base + "default_hammering.csv", def_rec);
  SaveFourierMotion(base + "default_hammering.json", def);
  written.push_back(base + "default_hammering.csv");
  written.push_back(base + "default_hammering.json");
  nlohmann::json manifest;
  manifest["format"] = kManifestFormat;
  manifest["version"] = kSubjectManifestVersion;
  manifest["seed"] = seed;
  manifest["sample_period_s"] = def.sample_period_s;
  manifest["samples"] = kHammerSamples;
  manifest["default"] = "default_hammering.csv";
  manifest["default_fourier"] = "default_hammering.json";
  manifest["joint"] = kHammerJoint;
  manifest["command"] = "teachbench ami generate --out DIR --seed " + std::to_string(seed);
  nlohmann::json subjects = nlohmann::json::array();
  for (const SubjectSpec& s : GeneratedSubjectSpecs(seed)) {
    const std::string file = s.id + ".csv";
    SaveJointRecording(base + file, GenerateSubject(def, s));
    written.push_back(base + file);
    subjects.push_back(SpecJson(s, file));
  }
  manifest["subjects"] = subjects;
  WriteFileAtomic(base + "subjects.json", manifest.dump(1) + "\n");
  written.push_back(base + "subjects.json");
  return written;
}

SubjectManifest LoadSubjectManifest(const std::string& path) { return SubjectManifestFromJson(ReadFile(path), path); }

SubjectManifest SubjectManifestFromJson(const std::string& text, const std::string& source) {
  const JsonDocument doc = JsonDocument::Parse(text, source);
  const JsonValue j = doc.root();
  CheckFormatVersion(j, kManifestFormat, kSubjectManifestVersion);
  SubjectManifest m;
  m.seed = j.get("seed").asUnsigned();
  m.default_file = j.string("default");
  const JsonValue subjects = j.get("subjects");
  for (const JsonValue& o : subjects.elements()) {
    SubjectSpec s;
    s.id = o.string("id");
    s.group = o.string("group");
    if (s.group != "slow" && s.group != "fast" && s.group != "weighted")
      o.fail("group", "expected slow, fast or weighted, got '" + s.group + "'");
    s.number = static_cast<int>(o.get("number").asInteger(INT32_MIN, INT32_MAX));
    s.alpha = o.number("alpha");
    s.w = o.positive("w");
    s.alpha_end = o.number("alpha_end");
    s.w_end = o.positive("w_end");
    s.noise_rad = o.number("noise_rad");
    s.tremor_rad = o.number("tremor_rad");
    s.tremor_hz = o.number("tremor_hz");
    s.lag_samples = static_cast<int>(o.get("lag_samples").asInteger(INT32_MIN, INT32_MAX));
    if (o.has("paper_decrease_percent")) s.paper_decrease_percent = o.number("paper_decrease_percent");
    if (o.has("paper_note")) s.paper_note = o.string("paper_note");
    m.files.push_back(o.string("file"));
    if (o.has("seed")) s.seed = o.get("seed").asUnsigned();
    m.subjects.push_back(std::move(s));
  }
  // what `ami generate` wrote beside them, for a reader and the other loaders
  j.number("sample_period_s", 0);
  j.integer("samples", 0, 0, INT64_MAX);
  j.string("default_fourier", "");
  j.string("joint", "");
  j.string("command", "");
  j.finishAll();
  return m;
}

}  // namespace tb
