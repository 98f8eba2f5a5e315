// How subcommands plug into the command line: each app/cmd_*.cc registers its
// CLI11 subcommand and the function that runs it once parsed.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace tb {

struct CommandRegistry {
  std::vector<std::pair<CLI::App*, std::function<int()>>> commands;
  void add(CLI::App* sub, std::function<int()> run) { commands.emplace_back(sub, std::move(run)); }
};

// One per command file.
void RegisterRenderCommand(CLI::App& app, CommandRegistry& reg);
void RegisterDmpCommands(CLI::App& app, CommandRegistry& reg);
void RegisterExportCommand(CLI::App& app, CommandRegistry& reg);
void RegisterReplayCommand(CLI::App& app, CommandRegistry& reg);
void RegisterSimCommands(CLI::App& app, CommandRegistry& reg);  // sim, inspect
void RegisterSkeletonCommands(CLI::App& app, CommandRegistry& reg);  // skeleton info|calibrate|generate
void RegisterTeachMeCommands(CLI::App& app, CommandRegistry& reg);   // teachme score|pretrain|finetune|teach|evaluate
void RegisterAmiCommands(CLI::App& app, CommandRegistry& reg);

}  // namespace tb
