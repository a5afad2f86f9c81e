#pragma once
// The mien subcommands, one file each (render_command.cpp, animate_command.cpp, ...): each adds
// its subcommand and options to the app and returns what runs it once the command line is parsed.
#include "mien/shot.h"

#include <CLI/CLI.hpp>

#include <functional>

namespace mien::cli {

struct Command {
  CLI::App* subcommand;
  std::function<int()> run;  // the exit code (mien/main.cpp lists them)
};

Command add_plan_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_preview_command(CLI::App& app);
Command add_animate_command(CLI::App& app);
Command add_rig_command(CLI::App& app);
Command add_analyze_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_measure_command(CLI::App& app);
Command add_farm_command(CLI::App& app);
Command add_export_command(CLI::App& app);

// SCRIPT, -o, --frames, --character, --keypoints, --fps, --lips: the options of every shot
// command (-o and --frames only where it writes frames).
void add_shot_options(CLI::App& command, ShotOptions& shot, bool writes_frames = true);

}  // namespace mien::cli
