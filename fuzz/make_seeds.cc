// Writes seed inputs for the formats the assets folder has no example of,
// through the engine's own writers: DMP files (plain, pose, ROS forcing),
// bed-bathing sessions, recording meta.json, network architecture files,
// teaching journals, teaching-session and model-folder manifests, taught-frame
// CSVs, pose libraries, NAO poses, recording folders and inspect --q texts; and
// mesh files (the bundled ones and small OBJ, STL and DAE files) behind the
// extension byte of fuzz_mesh. Usage: tb_fuzz_seeds CORPUS_DIR (creates
// CORPUS_DIR/dmp, session, meta, model_spec, teach_journal, teach_session,
// teachme_manifest, taught_csv, pose_library, nao_pose, mesh, recording,
// inspect_q).
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/learning/model_files.h"
#include "engine/model/pose_library.h"
#include "engine/model/urdf_loader.h"
#include "engine/motion/dmp_cli.h"
#include "engine/recording/recording_format.h"
#include "engine/recording/recording_writer.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/workflows/bed_bathing/avoid_zones.h"
#include "engine/workflows/bed_bathing/session.h"
#include "engine/workflows/teachme/journal.h"
#include "engine/workflows/teachme/models.h"
#include "engine/workflows/teachme/session.h"
#include "engine/workflows/teachme/taught_frames.h"
#include "fuzz/recording_input.h"

namespace fs = std::filesystem;

namespace {

// fuzz_mesh's first byte: 0 .obj, 1 .stl (2, the DAE seeds, read as .obj there
// and as .dae by fuzz_mesh_dae)
std::string MeshSeed(char ext, const std::string& file) { return std::string(1, ext) + file; }

// A binary STL of `triangles` (9 floats each), normals left 0 as many exporters do.
std::string BinaryStl(const std::vector<float>& triangles) {
  std::string out(80, ' ');
  out.replace(0, 14, "teachbench stl");
  const uint32_t n = static_cast<uint32_t>(triangles.size() / 9);
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (uint32_t t = 0; t < n; ++t) {
    const float normal[3] = {0, 0, 0};
    out.append(reinterpret_cast<const char*>(normal), sizeof normal);
    out.append(reinterpret_cast<const char*>(&triangles[9 * t]), 9 * sizeof(float));
    out.append(2, '\0');  // attribute byte count
  }
  return out;
}

// Writes a small recording through RecordingWriter into `dir`: a time stream,
// joint positions, velocities at half the rate, targets, an event stream with
// its own "t", a reward at a tenth of the rate and markers. Without `close` the
// folder is left as a killed writer leaves it (flushed, incomplete).
void WriteRecording(const std::string& dir, bool close) {
  tb::RecordingInfo info;
  info.scene = "assets/scenes/zeno_arm.json";
  info.seed = 7;
  info.rates_hz = {{"physics", 1000.0}, {"record", 100.0}};
  info.attributes = {{"workflow", "fuzz"}};
  tb::RecordingWriterOptions options;
  options.overwrite = true;
  options.sync_to_disk = false;
  tb::RecordingWriter w;
  w.create(dir, info, options);
  const int time = w.addStream("time", tb::StreamKind::kTime, {"t"}, {"s"}, 100);
  const int q = w.addStream("q", tb::StreamKind::kJointPositions, {"j1", "j2"}, {"rad", "rad"}, 100);
  const int qd = w.addStream("qd", tb::StreamKind::kJointVelocities, {"j1", "j2"}, {"rad/s", "rad/s"}, 50);
  const int target = w.addStream("target", tb::StreamKind::kJointTargets, {"j1", "j2"}, {"rad", "rad"}, 100);
  const int contact = w.addStream("contact", tb::StreamKind::kContactForces, {"t", "fz"}, {"s", "N"}, 0);
  const int reward = w.addStream("reward", tb::StreamKind::kReward, {"reward"}, {""}, 10);
  w.start();
  for (int i = 0; i < 12; ++i) {
    const double t = 0.01 * i;
    const double row_t[1] = {t}, row_q[2] = {0.1 * i, -0.05 * i}, row_c[2] = {t, 2.5 * i};
    w.append(time, row_t);
    w.append(q, row_q);
    w.append(target, row_q);
    if (i % 2 == 0) w.append(qd, row_q);
    if (i % 5 == 1) w.append(contact, row_c);
    if (i % 10 == 0) w.append(reward, row_t);
    if (i % 4 == 0) w.mark(t, i == 0 ? "start" : "step \"" + std::to_string(i) + "\", ok");
  }
  if (close) w.close();  // else the destructor flushes and leaves it incomplete
}

// meta.json and the stream files of the recording in `dir`, packed for fuzz_recording.
std::vector<std::string> RecordingFiles(const std::string& dir) {
  const std::string meta_text = tb::ReadFile(dir + "/meta.json");
  std::vector<std::string> files = {meta_text};
  for (const tb::StreamInfo& s : tb::ParseMetaText(meta_text, dir + "/meta.json").streams)
    files.push_back(fs::exists(dir + "/" + s.file) ? tb::ReadFile(dir + "/" + s.file) : std::string());
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tb_fuzz_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  const std::string assets = TB_ASSETS_DIR;
  for (const char* d : {"dmp", "session", "meta", "model_spec", "teach_journal", "teach_session", "teachme_manifest",
                        "taught_csv", "pose_library", "nao_pose", "mesh", "recording", "inspect_q"})
    fs::create_directories(root / d);

  tb::DmpLearnCliOptions learn;
  learn.demo_path = assets + "/trajectories/sawyer_wave.csv";
  learn.out_path = (root / "dmp/plain.json").string();
  tb::RunDmpLearn(learn);
  learn.demo_path = assets + "/demos/bed_bathing_wipe.csv";
  learn.out_path = (root / "dmp/pose.json").string();
  tb::RunDmpLearn(learn);
  learn.forcing = "ros";
  learn.orientation = "components";
  learn.out_path = (root / "dmp/pose_ros.json").string();
  tb::RunDmpLearn(learn);

  tb::BedBathingSession session;
  tb::WriteFileAtomic((root / "session/default.json").string(), tb::BedBathingSessionToJson(session));
  session.zones = tb::LoadAvoidZones(assets + "/zones/elbow_10cm.json");
  session.demo_path = "bed_bathing_wipe.csv";
  tb::WriteFileAtomic((root / "session/zones.json").string(), tb::BedBathingSessionToJson(session));

  tb::RecordingMeta meta;
  meta.info.scene = "bed_bathing";
  meta.info.seed = 3;
  meta.info.rates_hz["physics"] = 1000;
  meta.info.attributes["origin"] = "replay";
  tb::StreamInfo time;
  time.name = "time";
  time.kind = tb::StreamKind::kTime;
  time.columns = {"t"};
  time.units = {"s"};
  time.rate_hz = 1000;
  time.file = "time.bin";
  time.rows = 10;
  tb::StreamInfo markers;
  markers.name = tb::kMarkersStreamName;
  markers.kind = tb::StreamKind::kMarkers;
  markers.columns = {"t", "text"};
  markers.units = {"s", ""};
  markers.file = tb::kMarkersFileName;
  meta.streams = {time, markers};
  tb::WriteFileAtomic((root / "meta/open.json").string(), tb::MetaToJsonText(meta, false));
  meta.complete = true;
  tb::WriteFileAtomic((root / "meta/complete.json").string(), tb::MetaToJsonText(meta, true));

  // network architectures: TeachMe's three, an MLP, a DDPG agent and a GRU
  tb::WriteFileAtomic((root / "model_spec/skeleton_vae.json").string(), tb::SpecToJson(tb::SkeletonVaeSpec()));
  tb::WriteFileAtomic((root / "model_spec/policy.json").string(), tb::SpecToJson(tb::MappingPolicySpec()));
  tb::WriteFileAtomic((root / "model_spec/mlp.json").string(),
                      tb::SpecToJson(tb::MlpSpec::Make(3, {16, 8}, 2, tb::Activation::kRelu)));
  tb::DdpgSpec ddpg;
  ddpg.state_dim = 4;
  ddpg.action_low = {-1, 0};
  ddpg.action_high = {1, 2};
  tb::WriteFileAtomic((root / "model_spec/ddpg.json").string(), tb::SpecToJson(ddpg));
  tb::GruSpec gru;
  gru.input_dim = 13;
  gru.output_dim = 4;
  tb::WriteFileAtomic((root / "model_spec/gru.json").string(), tb::SpecToJson(gru));

  // teaching journals: one of each record; mode byte 0 (records, the target adds
  // the header and checksums) and 1 (the file as written)
  std::vector<tb::TeachRecord> records(6);
  records[0].op = tb::TeachRecord::Op::kConfirm;
  records[0].frame = 3;
  records[0].x_gt = Eigen::VectorXd::LinSpaced(tb::kNaoArmJointCount, -1.0, 1.0);
  records[0].prediction = Eigen::VectorXd::Constant(tb::kNaoArmJointCount, 0.25);
  records[0].L_p2 = 0.125;
  records[0].L_p3 = 0.5;
  records[1].op = tb::TeachRecord::Op::kSkip;
  records[1].frame = 4;
  records[1].reason = "occluded";
  records[2].op = tb::TeachRecord::Op::kUndo;
  records[2].frame = 3;
  records[3].op = tb::TeachRecord::Op::kUpdateNow;
  records[4].op = tb::TeachRecord::Op::kUpdate;
  records[4].update = 1;
  records[4].taught = 1;
  records[4].snapshot = "snapshots/policy_001";
  records[4].eval_L_p2 = 0.2;
  records[4].taught_L_p3 = 0.3;
  records[5] = records[0];
  records[5].frame = 5;
  std::string bodies(1, '\0'), file(1, '\1');
  file += "# teachbench teaching journal, version " + std::to_string(tb::kTeachJournalVersion) + "\n";
  for (size_t i = 0; i < records.size(); ++i) {
    records[i].seq = static_cast<long>(i) + 1;
    const std::string body = tb::TeachRecordJson(records[i]);
    char crc[16];
    std::snprintf(crc, sizeof crc, "%08x ", unsigned(tb::Crc32(body)));
    bodies += body + "\n";
    file += crc + body + "\n";
  }
  tb::WriteFileAtomic((root / "teach_journal/records").string(), bodies);
  tb::WriteFileAtomic((root / "teach_journal/file.tbj").string(), file);

  // the teaching-session and model-folder manifests
  tb::TeachMeSessionOptions teach;
  teach.clip = "waving_s01.skeleton";
  teach.models = "models";
  tb::WriteFileAtomic((root / "teach_session/session.json").string(), tb::TeachMeSessionManifestJson(teach));
  teach.clip = assets + "/skeletons/waving_s01.skeleton";
  teach.models = assets + "/ami/models";
  teach.update_every = 4;
  teach.eval_frames = 0;
  tb::WriteFileAtomic((root / "teach_session/absolute.json").string(), tb::TeachMeSessionManifestJson(teach));
  tb::TeachMeManifest manifest;
  tb::WriteFileAtomic((root / "teachme_manifest/pretrained.json").string(),
                      tb::TeachMeManifestJson(manifest, tb::SkeletonVaeSpec(), tb::NaoVaeSpec(), tb::MappingPolicySpec()));
  manifest.phase = 3;
  manifest.seed = 7;
  manifest.frames_taught = 12;
  manifest.phase3_updates = 2;
  manifest.data_json = R"({"skeleton":{"clips":["waving_s01.skeleton"]},"taught":[]})";
  manifest.phase3_json = R"({"batch":8})";
  manifest.metrics_json = R"({"L_p2":0.1})";
  tb::WriteFileAtomic((root / "teachme_manifest/finetuned.json").string(),
                      tb::TeachMeManifestJson(manifest, tb::SkeletonVaeSpec(), tb::NaoVaeSpec(), tb::MappingPolicySpec()));

  // a taught-frame CSV
  std::vector<tb::TaughtRow> taught(2);
  taught[0].clip = "waving_s01.skeleton";
  taught[0].frame = 0;
  taught[0].q = records[0].x_gt;
  taught[1].clip = "saluting_s02.skeleton";
  taught[1].frame = 17;
  taught[1].q = records[0].prediction;
  tb::WriteTaughtCsv((root / "taught_csv/taught.csv").string(), taught);

  // a pose library of a two-joint robot (what fuzz_pose_library loads)
  tb::PoseLibrary poses;
  poses.robot = "fuzz";
  poses.joints = {"j1", "j2"};
  poses.set("home", {0.0, 0.0});
  poses.set("reach", {0.5, -1.25});
  tb::SavePoseLibrary((root / "pose_library/poses_fuzz.json").string(), poses);

  // a NAO arm pose naming every joint
  std::string pose = "{";
  for (int i = 0; i < tb::kNaoArmJointCount; ++i)
    pose += std::string(i ? ", " : "") + "\"" + tb::kNaoArmJointNames[size_t(i)] + "\": " + std::to_string(0.1 * i);
  tb::WriteFileAtomic((root / "nao_pose/pose.json").string(), pose + "}\n");

  // meshes: the bundled ones, then small hand-made OBJ, STL (ASCII and binary) and DAE files
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(assets)) {
    std::string ext = e.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const char byte = ext == ".obj" ? 0 : ext == ".stl" ? 1 : ext == ".dae" ? 2 : -1;
    if (byte >= 0 && e.is_regular_file())
      tb::WriteFileAtomic((root / "mesh" / ("asset_" + e.path().filename().string())).string(),
                          MeshSeed(byte, tb::ReadFile(e.path().string())));
  }
  tb::WriteFileAtomic((root / "mesh/cube.obj").string(), MeshSeed(0, R"(# unit cube, quads
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
)"));
  tb::WriteFileAtomic((root / "mesh/groups.obj").string(), MeshSeed(0, R"(# normals, texture coordinates, groups, negative indices
mtllib missing.mtl
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
vt 0 0
vt 1 0
vt 0 1
vn 0 0 -1
vn 0 0 1
g bottom
usemtl red
f 1/1/1 3/3/1 2/2/1
g sides
s 1
f -4/1 -3/2 -1/3
f 1//2 4//2 3//2
l 1 2
p 3
)"));
  tb::WriteFileAtomic((root / "mesh/tri_ascii.stl").string(), MeshSeed(1, R"(solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 0 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
endsolid tetra
)"));
  tb::WriteFileAtomic((root / "mesh/tetra_binary.stl").string(),
                      MeshSeed(1, BinaryStl({0, 0, 0, 0, 1, 0, 1, 0, 0,  0, 0, 0, 1, 0, 0, 0, 0, 1,
                                             0, 0, 0, 0, 0, 1, 0, 1, 0,  1, 0, 0, 0, 1, 0, 0, 0, 1})));
  tb::WriteFileAtomic((root / "mesh/nodes.dae").string(), MeshSeed(2, R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="tri"><mesh>
    <source id="pos"><float_array id="pa" count="12">0 0 0 100 0 0 0 0 200 0 100 0</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
    <polylist count="1"><input semantic="VERTEX" source="#v" offset="0"/><vcount>4</vcount><p>0 1 2 3</p></polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node id="a"><translate>1 2 3</translate><rotate>0 0 1 90</rotate><scale>1 1 2</scale>
      <instance_geometry url="#tri"/>
      <node id="b"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#tri"/></node>
    </node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)"));

  // recordings written by RecordingWriter, packed with a mode byte (see fuzz/recording_input.h)
  const std::string rec = (root / "recording.tmp").string();
  WriteRecording(rec, true);
  const std::vector<std::string> complete = RecordingFiles(rec);
  const char* modes[] = {"align", "csv", "hdf5", "json"};
  for (int mode = 0; mode < 4; ++mode)
    tb::WriteFileAtomic((root / "recording" / (std::string("complete_") + modes[mode])).string(),
                        tb::fuzz::PackRecording(static_cast<char>(mode), complete));
  std::vector<std::string> cut = complete;
  const std::vector<tb::StreamInfo> streams = tb::ParseMetaText(complete[0], "meta.json").streams;
  for (size_t i = 0; i < streams.size(); ++i)
    if (streams[i].name == "q") cut[i + 1].resize(cut[i + 1].size() - 3);  // its last row cut short
  tb::WriteFileAtomic((root / "recording/truncated_csv").string(), tb::fuzz::PackRecording(4 | 1, cut));
  WriteRecording(rec, false);
  tb::WriteFileAtomic((root / "recording/incomplete_json").string(), tb::fuzz::PackRecording(4 | 3, RecordingFiles(rec)));
  fs::remove_all(rec);

  // inspect --q on the bundled Sawyer: every joint, one joint, none
  const tb::RobotModel sawyer = tb::LoadUrdf(assets + "/robots/sawyer/sawyer_arm.urdf");
  std::string q = "{";
  for (int d = 0; d < sawyer.numDofs(); ++d)
    q += std::string(d ? ", " : "") + "\"" + sawyer.dofJoint(d).name + "\": " + std::to_string(0.25 * d - 0.5);
  tb::WriteFileAtomic((root / "inspect_q/all.json").string(), q + "}");
  tb::WriteFileAtomic((root / "inspect_q/one.json").string(), "{\"right_j1\": 0.5}");
  tb::WriteFileAtomic((root / "inspect_q/none.json").string(), "{}");
  std::printf("seeds written to %s\n", root.c_str());
  return 0;
}
