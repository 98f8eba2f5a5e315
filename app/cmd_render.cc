// `teachbench render SCENE --out FILE.png`: the 3D view of a scene, headless.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/cli_util.h"
#include "app/command.h"
#include "engine/core/error.h"
#include "ui/headless.h"
#include "engine/core/atomic_file.h"

namespace tb {

void RegisterRenderCommand(CLI::App& app, CommandRegistry& reg) {
  struct Opt {
    std::string scene, out, camera = "scene";
    int w = 1280, h = 720;
    bool overwrite = false;
    std::string skeleton;
    int frame = -1;
  };
  auto o = std::make_shared<Opt>();
  auto* sub = app.add_subcommand("render", "Render a scene's 3D view to a PNG (headless, EGL)");
  sub->add_option("SCENE", o->scene, "Scene file or bundled scene name")->required();
  sub->add_option("--out", o->out, "Output PNG")->required();
  sub->add_option("--width", o->w, "Width in pixels")->capture_default_str();
  sub->add_option("--height", o->h, "Height in pixels")->capture_default_str();
  sub->add_option("--camera", o->camera, "Preset (scene, iso, front, side, top) or yaw_deg,pitch_deg,distance[,tx,ty,tz]")
      ->capture_default_str();
  sub->add_flag("--overwrite", o->overwrite, "Replace an existing --out file");
  sub->add_option("--skeleton", o->skeleton,
                  "An NTU .skeleton clip: draw its calibrated frame --frame beside the scene's workflow robot");
  sub->add_option("--frame", o->frame, "With --skeleton: the 0-based frame index in the file (default: the first kept)");
  reg.add(sub, [o] {
    CheckSize(o->w, o->h);
    std::string path = CheckedScenePath(o->scene);
    if (o->skeleton.empty() && o->frame >= 0) ThrowUserError("--frame", "", "needs --skeleton");
    SkeletonShow show;
    show.path = o->skeleton;
    show.frame = o->frame;
    Image img = RenderScene(path, o->w, o->h, o->camera, o->skeleton.empty() ? nullptr : &show);
    if (!o->overwrite && tb::Exists(o->out))
      ThrowUserError(o->out, "", "exists; pass --overwrite to replace it");
    EnsureParent(o->out);
    WritePng(o->out, img);
    std::printf("%s\n", std::filesystem::absolute(o->out).string().c_str());
    return 0;
  });
}

}  // namespace tb
