// Writes seed inputs for the formats the assets folder has no example of,
// through the engine's own writers: DMP files (plain, pose, ROS forcing),
// bed-bathing sessions, recording meta.json, network architecture files,
// teaching journals, teaching-session and model-folder manifests, taught-frame
// CSVs, pose libraries and NAO poses. Usage: tb_fuzz_seeds CORPUS_DIR (creates
// CORPUS_DIR/dmp, session, meta, model_spec, teach_journal, teach_session,
// teachme_manifest, taught_csv, pose_library, nao_pose).
#include <cstdio>
#include <filesystem>
#include <string>

#include "engine/core/atomic_file.h"
#include "engine/learning/model_files.h"
#include "engine/model/pose_library.h"
#include "engine/motion/dmp_cli.h"
#include "engine/recording/recording_format.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/workflows/bed_bathing/avoid_zones.h"
#include "engine/workflows/bed_bathing/session.h"
#include "engine/workflows/teachme/journal.h"
#include "engine/workflows/teachme/models.h"
#include "engine/workflows/teachme/session.h"
#include "engine/workflows/teachme/taught_frames.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tb_fuzz_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  const std::string assets = TB_ASSETS_DIR;
  for (const char* d : {"dmp", "session", "meta", "model_spec", "teach_journal", "teach_session", "teachme_manifest",
                        "taught_csv", "pose_library", "nao_pose"})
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
  std::printf("seeds written to %s\n", root.c_str());
  return 0;
}
