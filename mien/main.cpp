// mien: script -> timeline (anim/) -> per-frame control meshes -> path-traced EXR frames (render/).
// Exit codes (docs/FARM.md): 0 everything asked for was written; 2 bad input (one line naming
// file and place, nothing written; `analyze --batch`: some line got an error object); 3 a
// planned shot that no longer matches its manifest (plan it again); 1 any other failure (a
// write that failed, a bug; `compare`: a frame failed). A process ended by a signal gets the
// shell's 128 + N.
// Each subcommand is a file of its own (commands.h).
#include "base/input_error.h"
#include "base/temporary_file.h"
#include "mien/commands.h"
#include "mien/shot_plan.h"
#include "mien/version.h"

#include <cstdio>

using namespace mien;

int main(int argc, char** argv) {
  remove_temporaries_on_signals();
  CLI::App app{"mien: text-driven emotional facial animation, rendered to color-managed EXR"};
  app.require_subcommand(1);
  app.set_version_flag("--version", cli::version_report());
  const cli::Command commands[] = {cli::add_plan_command(app),    cli::add_render_command(app),
                                   cli::add_preview_command(app), cli::add_animate_command(app),
                                   cli::add_rig_command(app),     cli::add_analyze_command(app),
                                   cli::add_compare_command(app), cli::add_measure_command(app),
                                   cli::add_farm_command(app),    cli::add_export_command(app)};

  // One line, like every other input error.
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return std::string("mien: ") + e.what() + "\n"; });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const cli::Command& command : commands)
      if (*command.subcommand) return command.run();
    return 2;  // unreachable: require_subcommand(1)
  } catch (const InputError& e) {
    std::fprintf(stderr, "mien: %s\n", e.what());
    return 2;
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "mien: %s\n", e.what());
    return 2;
  } catch (const cli::PlanMismatch& e) {
    std::fprintf(stderr, "mien: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mien: %s\n", e.what());
    return 1;
  }
}
