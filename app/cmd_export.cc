// `teachbench export RECORDING... --format csv|hdf5|json --out PATH`.
#include <cstdio>
#include <memory>

#include "app/command.h"
#include "engine/recording/export.h"

namespace tb {

void RegisterExportCommand(CLI::App& app, CommandRegistry& reg) {
  struct Opt {
    std::vector<std::string> dirs;
    std::string format = "hdf5", out;
    ExportOptions options;
  };
  auto o = std::make_shared<Opt>();
  auto* sub = app.add_subcommand("export", "Export recordings to CSV (a file per stream), HDF5 (robomimic layout) or JSON");
  sub->add_option("RECORDING", o->dirs, "Recording folders (several become several HDF5 demos)")->required();
  sub->add_option("--format", o->format, "csv | hdf5 | json")->capture_default_str();
  sub->add_option("--out", o->out, "Output folder (csv) or file (hdf5, json)")->required();
  sub->add_flag("--allow-partial", o->options.allow_partial, "Also export incomplete or truncated recordings");
  sub->add_flag("--overwrite", o->options.overwrite, "Replace an existing output");
  reg.add(sub, [o] {
    ExportRecordings(o->dirs, ParseExportFormat(o->format), o->out, o->options);
    std::printf("exported %zu recording(s) to %s\n", o->dirs.size(), o->out.c_str());
    return 0;
  });
}

}  // namespace tb
