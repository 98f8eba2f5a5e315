#include "engine/workflows/bed_bathing/wipe_demo.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/scene/scene.h"

namespace tb {
namespace {

using json = nlohmann::json;

struct Capsule {
  Eigen::Vector3d a, b;
  double r;
};

const PersonPart* findPart(const PersonBody& person, const std::string& name) {
  for (const PersonPart& p : person.parts)
    if (p.name == name) return &p;
  return nullptr;
}

Capsule partCapsule(const PersonPart& part) {
  const Geometry& g = part.geometry;
  Capsule c;
  c.r = g.size.x();
  Eigen::Vector3d centre = g.origin.translation();
  if (g.type == GeometryType::kCapsule) {
    Eigen::Vector3d half = g.origin.linear().col(2) * (g.size.y() / 2);
    c.a = centre - half;
    c.b = centre + half;
  } else {  // sphere
    c.a = c.b = centre;
  }
  return c;
}

double segmentDistance(const Eigen::Vector3d& p, const Capsule& c) {
  Eigen::Vector3d ab = c.b - c.a;
  double len2 = ab.squaredNorm();
  double s = len2 > 0 ? std::clamp((p - c.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (c.a + s * ab)).norm();
}

// Largest t >= 0 with a + t n inside the capsule, or -1 when the ray misses it.
// The distance to a segment is convex along a ray: ternary search for its
// minimum, then bisection on the increasing side.
double rayExit(const Eigen::Vector3d& a, const Eigen::Vector3d& n, const Capsule& c) {
  const double t_max = 0.5;
  double lo = 0, hi = t_max;
  for (int i = 0; i < 100; ++i) {
    double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (segmentDistance(a + m1 * n, c) < segmentDistance(a + m2 * n, c)) hi = m2; else lo = m1;
  }
  double t_min = (lo + hi) / 2;
  if (segmentDistance(a + t_min * n, c) > c.r) return -1;
  lo = t_min;
  hi = t_max;
  for (int i = 0; i < 100; ++i) {
    double m = (lo + hi) / 2;
    if (segmentDistance(a + m * n, c) <= c.r) lo = m; else hi = m;
  }
  return lo;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

double minimumJerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 - 15 * x + 6 * x * x);
}

Eigen::Vector3d axisPoint(const ArmAxis& arm, double u) {
  double lu = arm.upperLength();
  if (u <= lu) return arm.upper_a + u * (arm.upper_b - arm.upper_a).normalized();
  return arm.fore_a + (u - lu) * (arm.fore_b - arm.fore_a).normalized();
}

// Arm direction at u, blended over +-4 cm around the elbow so the cloth turns
// smoothly with a flexed arm (the elbow pose points along the bisector).
Eigen::Vector3d axisDirection(const ArmAxis& arm, double u) {
  Eigen::Vector3d du = (arm.upper_b - arm.upper_a).normalized();
  Eigen::Vector3d df = (arm.fore_b - arm.fore_a).normalized();
  double w = smoothstep((u - (arm.upperLength() - 0.04)) / 0.08);
  return ((1 - w) * du + w * df).normalized();
}

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json strokeJson(const WipeStroke& s) { return {{"t0", s.t0}, {"t_elbow", s.t_elbow}, {"t1", s.t1}}; }

json motionsJson(const std::vector<WipeMotionSpec>& motions) {
  json a = json::array();
  for (const WipeMotionSpec& m : motions) {
    json segs = json::array();
    for (const WipeSegmentSpec& s : m.segments)
      segs.push_back({{"stroke", s.stroke}, {"part", s.part}, {"start", vec(s.start)}, {"goal", vec(s.goal)}});
    a.push_back({{"name", m.name}, {"segments", segs}});
  }
  return a;
}

JsonValue Need(const JsonValue& j, const char* key) {
  const JsonValue v = j.find(key);
  if (!v) j.fail(std::string("missing key '") + key + "'");
  return v;
}

double Number(const JsonValue& j, const char* key) {
  const JsonValue v = Need(j, key);
  if (!v.isNumber()) v.fail("expected a number, got " + v.shown());
  return v.asNumber();
}

std::string Text(const JsonValue& j, const char* key) {
  const JsonValue v = Need(j, key);
  if (!v.isString()) v.fail("expected a string, got " + v.shown());
  return v.asString();
}

Eigen::VectorXd Pose7(const JsonValue& j, const char* key) {
  const JsonValue v = Need(j, key);
  if (!v.isArray() || v.size() != 7) v.fail("expected 7 numbers (x, y, z, qw, qx, qy, qz)");
  Eigen::VectorXd out = v.asVector(7);
  // a wipe happens within reach of a bed: positions beyond 100 m (1e308 once
  // overflowed the DMP's rollout into an Eigen index assertion) are typos
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(out[i]) <= 100.0)) v[size_t(i)].fail("position must be within +-100 m, got " + v[size_t(i)].shown());
  for (int i = 3; i < 7; ++i)
    if (!(std::abs(out[i]) <= 1e6)) v[size_t(i)].fail("quaternion component must be within +-1e6, got " + v[size_t(i)].shown());
  if (out.tail<4>().norm() < 1e-6) v.fail("quaternion (qw, qx, qy, qz) is zero");
  out.tail<4>().normalize();
  return out;
}

WipeStroke StrokeFrom(const JsonValue& j) {
  WipeStroke s{Number(j, "t0"), Number(j, "t_elbow"), Number(j, "t1")};
  if (!(s.t0 < s.t_elbow && s.t_elbow < s.t1)) j.fail("expected t0 < t_elbow < t1");
  return s;
}

}  // namespace

ArmAxis RightArmAxis(const PersonBody& person) {
  const PersonPart* up = findPart(person, person.right_arm.upper_arm);
  const PersonPart* fo = findPart(person, person.right_arm.forearm);
  if (!up || !fo) throw std::invalid_argument("RightArmAxis: person has no right arm");
  Capsule cu = partCapsule(*up), cf = partCapsule(*fo);
  ArmAxis arm;
  // capsules run shoulder -> elbow and elbow -> wrist; orient by the landmarks
  if ((cu.a - person.right_shoulder).norm() > (cu.b - person.right_shoulder).norm()) std::swap(cu.a, cu.b);
  if ((cf.a - person.right_wrist).norm() < (cf.b - person.right_wrist).norm()) std::swap(cf.a, cf.b);
  arm.upper_a = cu.a;
  arm.upper_b = cu.b;
  arm.fore_a = cf.a;
  arm.fore_b = cf.b;
  arm.upper_radius = cu.r;
  arm.fore_radius = cf.r;
  return arm;
}

Eigen::VectorXd WipePose(const PersonBody& person, double u, double phi, double press_m,
                         const WipeDemoOptions& options) {
  const ArmAxis arm = RightArmAxis(person);
  const Eigen::Vector3d a = axisPoint(arm, u);
  const Eigen::Vector3d d = axisDirection(arm, u);
  const Eigen::Vector3d up = (Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(d) * d).normalized();
  Eigen::Vector3d lateral = d.cross(Eigen::Vector3d::UnitZ()).normalized();  // outer side
  // on the forearm the outer side is the one away from the upper arm (a flexed
  // forearm's d x up points back at the upper arm)
  if (u > arm.upperLength() && lateral.dot(arm.upper_a - arm.upper_b) > 0) lateral = -lateral;
  const Eigen::Vector3d n = (std::cos(phi) * up + std::sin(phi) * lateral).normalized();
  // skin: where rays from the axis leave the union of the right arm's parts;
  // the flat cloth rests on the highest skin point under its length (it
  // bridges the step from the upper arm down to the thinner forearm)
  auto skin = [&](double uu, const Eigen::Vector3d& dir) {
    const Eigen::Vector3d aa = axisPoint(arm, uu);
    double t = 0;
    const PersonBody::ArmParts& ra = person.right_arm;
    for (const std::string& name : {ra.upper_arm, ra.forearm, ra.shoulder, ra.hand})
      if (const PersonPart* p = findPart(person, name)) t = std::max(t, rayExit(aa, dir, partCapsule(*p)));
    return Eigen::Vector3d(aa + t * dir);
  };
  double h = (skin(u, n) - a).dot(n);
  const int kFoot = 8;
  for (int i = -kFoot; i <= kFoot; ++i) {
    const double uu = u + options.cloth_half_length_m * i / kFoot;
    if (uu < 0 || uu > arm.length()) continue;
    h = std::max(h, (skin(uu, n) - a).dot(n));
  }
  const Eigen::Vector3d centre = a + (h + options.cloth_half_thickness_m - press_m) * n;
  Eigen::Matrix3d R;
  const Eigen::Vector3d z = -n;
  const Eigen::Vector3d x = (d - d.dot(z) * z).normalized();
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  Eigen::VectorXd out(7);
  out << centre, q.w() + 0.0, q.x() + 0.0, q.y() + 0.0, q.z() + 0.0;  // + 0.0: no "-0" in the files
  return out;
}

WipeDemo GenerateWipeDemo(const PersonBody& person, const WipeDemoOptions& o) {
  const ArmAxis arm = RightArmAxis(person);
  const double u0 = o.start_offset_m, u1 = arm.length() - o.end_offset_m, ue = arm.upperLength();
  const double curve = o.torso_curve_deg * M_PI / 180.0;
  const int nd = int(std::lround(o.descending_duration_s / o.sample_dt_s));
  const int na = int(std::lround(o.ascending_duration_s / o.sample_dt_s));
  const double td = nd * o.sample_dt_s, ta = na * o.sample_dt_s;
  WipeDemo demo;
  demo.trajectory.times.resize(nd + na + 1);
  demo.trajectory.positions.resize(nd + na + 1, 7);
  Eigen::Vector4d prev(1, 0, 0, 0);
  for (int k = 0; k <= nd + na; ++k) {
    const double t = k * o.sample_dt_s;
    double u, phi;
    if (k <= nd) {
      u = u0 + (u1 - u0) * minimumJerk(t / td);
      double w = std::sin(M_PI * std::clamp((u - u0) / (ue - u0), 0.0, 1.0));
      phi = -curve * w * w;  // towards the torso on the upper arm
    } else {
      u = u1 + (u0 - u1) * minimumJerk((t - td) / ta);
      double w = std::sin(M_PI * std::clamp((u1 - u) / (u1 - ue), 0.0, 1.0));
      phi = 0.5 * curve * w * w;  // slightly outwards on the forearm on the way back
    }
    Eigen::VectorXd p = WipePose(person, u, phi, o.press_depth_m, o);
    Eigen::Vector4d q = p.tail<4>();
    if (q.dot(prev) < 0) q = -q;  // continuous quaternion signs
    prev = q;
    p.tail<4>() = q + Eigen::Vector4d::Zero();
    demo.trajectory.times[k] = t;
    demo.trajectory.positions.row(k) = p.transpose();
  }
  // the elbow crossing, rounded to a sample so both halves share it
  auto crossing = [&](double from, double to, double duration, double t_start) {
    double s = (ue - from) / (to - from);
    double lo = 0, hi = 1;
    for (int i = 0; i < 80; ++i) {
      double m = (lo + hi) / 2;
      if (minimumJerk(m) < s) lo = m; else hi = m;
    }
    return t_start + std::round(lo * duration / o.sample_dt_s) * o.sample_dt_s;
  };
  demo.descending = {0.0, crossing(u0, u1, td, 0.0), td};
  demo.ascending = {td, crossing(u1, u0, ta, td), td + ta};
  return demo;
}

std::vector<WipeMotionSpec> MakeWipeMotions(const PersonBody& person, bool flexed, const WipeDemoOptions& o) {
  const ArmAxis arm = RightArmAxis(person);
  const double u0 = o.start_offset_m, u1 = arm.length() - o.end_offset_m, ue = arm.upperLength();
  std::vector<WipeMotionSpec> out;
  for (int pair = 0; pair < 2; ++pair) {
    const double phi = pair == 0 ? 0.0 : o.second_pair_deg * M_PI / 180.0;
    Eigen::VectorXd s = WipePose(person, u0, phi, o.press_depth_m, o);
    // a flexed arm's second pair passes over the top of the elbow (its sides
    // are the two limbs' outer sides, which differ)
    Eigen::VectorXd e = WipePose(person, ue, flexed ? 0.0 : phi, o.press_depth_m, o);
    Eigen::VectorXd w = WipePose(person, u1, phi, o.press_depth_m, o);
    const std::string n = std::to_string(pair + 1);
    WipeMotionSpec down{"descending " + n, {}}, back{"ascending " + n, {}};
    if (!flexed) {
      down.segments.push_back({"descending", "full", s, w});
      back.segments.push_back({"ascending", "full", w, s});
    } else {
      down.segments.push_back({"descending", "upper_arm", s, e});
      down.segments.push_back({"descending", "forearm", e, w});
      back.segments.push_back({"ascending", "forearm", w, e});
      back.segments.push_back({"ascending", "upper_arm", e, s});
    }
    out.push_back(std::move(down));
    out.push_back(std::move(back));
  }
  return out;
}

WipePairsFile MakeWipePairs(const PersonBody& straight, const PersonBody& flexed, const WipeDemo& demo,
                            const WipeDemoOptions& options) {
  WipePairsFile f;
  f.descending = demo.descending;
  f.ascending = demo.ascending;
  f.straight = MakeWipeMotions(straight, false, options);
  f.flexed = MakeWipeMotions(flexed, true, options);
  return f;
}

std::string WipePairsToJson(const WipePairsFile& f) {
  json j;
  j["format"] = "teachbench-wipe-pairs";
  j["version"] = kWipePairsVersion;
  j["demo"] = "bed_bathing_wipe.csv";
  j["poses"] = "cloth centre x, y, z (m, world), qw, qx, qy, qz; tool +z into the arm";
  j["strokes"] = {{"descending", strokeJson(f.descending)}, {"ascending", strokeJson(f.ascending)}};
  j["arms"] = {{"straight", motionsJson(f.straight)}, {"flexed", motionsJson(f.flexed)}};
  return j.dump(2) + "\n";
}

WipePairsFile WipePairsFromJson(const std::string& text, const std::string& src) {
  const JsonValue j = JsonDocument::Parse(text, src).root();
  CheckFormatVersion(j, "teachbench-wipe-pairs", kWipePairsVersion);
  WipePairsFile f;
  const JsonValue strokes = Need(j, "strokes");
  f.descending = StrokeFrom(Need(strokes, "descending"));
  f.ascending = StrokeFrom(Need(strokes, "ascending"));
  const JsonValue arms = Need(j, "arms");
  f.straight = WipeMotionsFromJson(Need(arms, "straight"));
  f.flexed = WipeMotionsFromJson(Need(arms, "flexed"));
  j.string("demo", "");   // notes for a reader: the demo it was made from,
  j.string("poses", "");  // the pose layout
  j.finishAll();
  return f;
}

WipePairsFile LoadWipePairs(const std::string& path) { return WipePairsFromJson(ReadFile(path), path); }

std::string WipeMotionsToJson(const std::vector<WipeMotionSpec>& motions) { return motionsJson(motions).dump(); }

std::vector<WipeMotionSpec> WipeMotionsFromJson(const JsonValue& j) {
  if (!j.isArray() || j.empty()) j.fail("expected a non-empty list of motions");
  std::vector<WipeMotionSpec> out;
  for (const JsonValue& mj : j.elements()) {
    WipeMotionSpec m;
    m.name = Text(mj, "name");
    const JsonValue segs = Need(mj, "segments");
    if (!segs.isArray() || segs.empty()) segs.fail("expected a non-empty list");
    for (const JsonValue& q : segs.elements()) {
      WipeSegmentSpec s;
      s.stroke = Text(q, "stroke");
      if (s.stroke != "descending" && s.stroke != "ascending")
        q.fail("stroke", "expected descending or ascending, got '" + s.stroke + "'");
      s.part = Text(q, "part");
      if (s.part != "full" && s.part != "upper_arm" && s.part != "forearm")
        q.fail("part", "expected full, upper_arm or forearm, got '" + s.part + "'");
      s.start = Pose7(q, "start");
      s.goal = Pose7(q, "goal");
      q.finish();
      m.segments.push_back(std::move(s));
    }
    mj.finish();
    out.push_back(std::move(m));
  }
  return out;
}

Trajectory SliceTrajectory(const Trajectory& demo, double t_from, double t_to) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index k = 0; k < demo.samples(); ++k)
    if (demo.times[k] >= t_from - 1e-9 && demo.times[k] <= t_to + 1e-9) rows.push_back(k);
  Trajectory out;
  out.times.resize(Eigen::Index(rows.size()));
  out.positions.resize(Eigen::Index(rows.size()), demo.dims());
  for (size_t i = 0; i < rows.size(); ++i) {
    out.times[Eigen::Index(i)] = demo.times[rows[i]] - demo.times[rows.front()];
    out.positions.row(Eigen::Index(i)) = demo.positions.row(rows[i]);
  }
  return out;
}

Trajectory SegmentDemo(const WipeDemo& demo, const WipeSegmentSpec& seg) {
  const WipeStroke& s = seg.stroke == "ascending" ? demo.ascending : demo.descending;
  // descending: upper arm first; ascending: forearm first
  const bool upper_first = seg.stroke != "ascending";
  if (seg.part == "full") return SliceTrajectory(demo.trajectory, s.t0, s.t1);
  const bool first = (seg.part == "upper_arm") == upper_first;
  return first ? SliceTrajectory(demo.trajectory, s.t0, s.t_elbow) : SliceTrajectory(demo.trajectory, s.t_elbow, s.t1);
}

std::vector<std::string> WipeDemoColumns() { return {"t", "x", "y", "z", "qw", "qx", "qy", "qz"}; }

std::vector<std::string> WriteBundledWipeDemo(const std::string& dir, const WipeDemoOptions& options) {
  SceneDesc desc = LoadScene(ResolveScenePath("bed_bathing"));
  PersonDesc straight = desc.person, flexed = desc.person;
  straight.arm_pose = "straight";
  flexed.arm_pose = "flexed";
  const PersonBody ps = MakePerson(straight), pf = MakePerson(flexed);
  const WipeDemo demo = GenerateWipeDemo(ps, options);
  Eigen::MatrixXd table(demo.trajectory.samples(), 8);
  table.col(0) = demo.trajectory.times;
  table.rightCols(7) = demo.trajectory.positions;
  const std::string csv = dir + "/bed_bathing_wipe.csv", pairs = dir + "/bed_bathing_wipe_pairs.json";
  WriteCsvAtomic(csv, WipeDemoColumns(), table, 12);
  WriteFileAtomic(pairs, WipePairsToJson(MakeWipePairs(ps, pf, demo, options)));
  return {csv, pairs};
}

WipeDemo LoadWipeDemo(const std::string& csv_path, const WipePairsFile& pairs) {
  const CsvTable table = ReadCsv(csv_path);
  const std::vector<std::string> cols = WipeDemoColumns();
  WipeDemo demo;
  demo.trajectory.times.resize(table.data.rows());
  demo.trajectory.positions.resize(table.data.rows(), 7);
  for (size_t c = 0; c < cols.size(); ++c) {
    int k = table.column(cols[c]);
    if (k < 0) ThrowUserError(csv_path, "header", "missing column '" + cols[c] + "' (need t,x,y,z,qw,qx,qy,qz)");
    if (c == 0) demo.trajectory.times = table.data.col(k);
    else demo.trajectory.positions.col(Eigen::Index(c - 1)) = table.data.col(k);
  }
  validateTrajectory(demo.trajectory, csv_path, 4);
  demo.descending = pairs.descending;
  demo.ascending = pairs.ascending;
  const double t_last = demo.trajectory.times[demo.trajectory.samples() - 1];
  for (const WipeStroke* s : {&demo.descending, &demo.ascending})
    if (s->t0 < demo.trajectory.times[0] - 1e-9 || s->t1 > t_last + 1e-9)
      ThrowUserError(csv_path, "t", "the pairs file's stroke times lie outside the demonstration's time range");
  return demo;
}

std::string BundledWipeDemoPath() { return AssetsDir() + "/demos/bed_bathing_wipe.csv"; }
std::string BundledWipePairsPath() { return AssetsDir() + "/demos/bed_bathing_wipe_pairs.json"; }

WipeDemo SplitRecordedWipe(const Trajectory& path, const PersonBody& person) {
  const Eigen::Index n = path.samples();
  if (n < 10)
    ThrowUserError("recorded demo", "", "only " + std::to_string(n) +
                                            " samples; drag the tool for at least 0.2 s while the simulation runs");
  WipeDemo d;
  d.trajectory = path;
  // strokes: out to the farthest sample and back; the elbow split at the sample nearest the elbow
  Eigen::Index turn = 0;
  double far = -1;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double dist = (path.positions.row(k).head<3>() - path.positions.row(0).head<3>()).norm();
    if (dist > far) {
      far = dist;
      turn = k;
    }
  }
  turn = std::clamp<Eigen::Index>(turn, 3, n - 4);
  const Eigen::Vector3d elbow = person.right_elbow;
  auto nearest = [&](Eigen::Index a, Eigen::Index b) {
    Eigen::Index best = (a + b) / 2;
    double bd = 1e9;
    for (Eigen::Index k = a + 1; k < b; ++k) {
      const double dd = (path.positions.row(k).head<2>().transpose() - elbow.head<2>()).norm();
      if (dd < bd) {
        bd = dd;
        best = k;
      }
    }
    return best;
  };
  const Eigen::VectorXd& t = path.times;
  d.descending = {t[0], t[nearest(0, turn)], t[turn]};
  d.ascending = {t[turn], t[nearest(turn, n - 1)], t[n - 1]};
  return d;
}

}  // namespace tb
