// Writes seed inputs for the formats the assets folder has no example of,
// through the engine's own writers: DMP files (plain, pose, ROS forcing),
// bed-bathing sessions and recording meta.json. Usage: tb_fuzz_seeds CORPUS_DIR
// (creates CORPUS_DIR/dmp, session, meta).
#include <cstdio>
#include <filesystem>
#include <string>

#include "engine/core/atomic_file.h"
#include "engine/motion/dmp_cli.h"
#include "engine/recording/recording_format.h"
#include "engine/workflows/bed_bathing/avoid_zones.h"
#include "engine/workflows/bed_bathing/session.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tb_fuzz_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  const std::string assets = TB_ASSETS_DIR;
  for (const char* d : {"dmp", "session", "meta"}) fs::create_directories(root / d);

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
  std::printf("seeds written to %s\n", root.c_str());
  return 0;
}
