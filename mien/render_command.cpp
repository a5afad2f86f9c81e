// mien render: a planned shot's frames path-traced to SHOT.####.exr (resuming: frames already
// rendered from the same inputs are skipped), and the contact sheet once the whole shot is
// finished. Given a script instead of a shot directory it plans the shot into -o first.
#include "mien/character_mesh.h"
#include "mien/commands.h"
#include "mien/contact_sheet.h"
#include "mien/progress.h"
#include "mien/shot_plan.h"
#include "render/film/renderer.h"

#include <tbb/global_control.h>

#include <map>
#include <memory>
#include <numeric>

namespace fs = std::filesystem;

namespace mien::cli {
namespace {

struct RenderOptions {
  int threads = 0;
  bool force = false;
  ProgressFormat progress = ProgressFormat::text;
};

// The options that a plan fixes, refused with a shot directory.
constexpr const char* kPlannedOptions[] = {"-o", "--character", "--keypoints", "--fps",
                                           "--preset", "--resolution", "--samples", "--scene", "--denoise", "--no-denoise"};

// The poses around the frame being rendered, each computed once as the range goes on: motion
// blur needs the previous and next frame's, always from the animation (never from an earlier
// render), so frame N alone is frame N of the whole clip.
class PoseWindow {
 public:
  explicit PoseWindow(const PlannedShot& plan) : plan_(plan) {}
  const std::vector<Imath::V3f>& pose(int frame) {
    frame = std::clamp(frame, 1, plan_.frame_count());  // the clip's ends hold still beyond
    std::erase_if(poses_, [frame](const auto& p) { return p.first < frame - 2; });  // keeps the three a frame needs
    auto it = poses_.find(frame);
    if (it == poses_.end()) it = poses_.emplace(frame, plan_.pose(frame)).first;
    return it->second;
  }

 private:
  const PlannedShot& plan_;
  std::map<int, std::vector<Imath::V3f>> poses_;
};

int render_plan(const PlannedShot& plan, const std::optional<std::string>& frames, const RenderOptions& r) {
  const FrameRange range = frame_range(frames, plan.frame_count());
  // Everything that can refuse the input is built before the first file is written.
  render::Renderer renderer(render_topology(plan.character), character_looks(plan.character, plan.looks()), plan.scene(),
                            plan.preset);
  prepare_output_dir(plan.dir);
  prepare_output_dir(plan.record_file(1).parent_path());
  Progress progress(r.progress, plan.shot, range.last - range.first + 1);
  PoseWindow poses(plan);
  for (int frame = range.first; frame <= range.last; ++frame) {
    if (!r.force && plan.finished(frame)) {
      progress.skipped(frame);
      continue;
    }
    progress.started(frame);
    render::FrameImage image =
        renderer.motion_blur()
            ? renderer.render(render::Renderer::FrameMotion{poses.pose(frame - 1), poses.pose(frame), poses.pose(frame + 1)}, frame)
            : renderer.render(poses.pose(frame), frame);
    image.frames_per_second = plan.fps;  // the EXR's framesPerSecond and timeCode
    renderer.write_exr(image, plan.frame_file(frame));
    plan.record_finished(frame);
    progress.finished(frame, plan.preset.samples_per_pixel, renderer.last_timings().geometry_seconds);
  }
  // The frames outside the range are checked by their records only: hashing every frame of a
  // long shot at the end of each chunk would cost more than the chunk.
  bool complete = true;
  for (int frame = 1; frame <= plan.frame_count() && complete; ++frame)
    complete = (frame >= range.first && frame <= range.last) || plan.recorded(frame);
  if (complete) {
    std::vector<int> all(static_cast<std::size_t>(plan.frame_count()));
    std::iota(all.begin(), all.end(), 1);
    write_contact_sheet(plan, all);
  }
  progress.range_finished(complete);
  return 0;
}

int run_render(const CLI::App& command, const ShotOptions& o, const LookOptions& look, const RenderOptions& r) {
  std::optional<tbb::global_control> limit;
  if (r.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, r.threads);
  if (is_shot_dir(o.script)) {
    for (const char* name : kPlannedOptions)
      if (command.count(name) > 0)
        throw UsageError(std::string(name) + ": " + o.script + " is a planned shot, whose settings are fixed (mien plan changes them)");
    const PlannedShot plan(o.script);
    return render_plan(plan, o.frames, r);
  }
  if (o.out.empty()) throw UsageError("render " + o.script + ": -o DIR is needed with a script (or give a planned shot directory)");
  plan_shot(o, look);
  const PlannedShot plan(o.out);
  return render_plan(plan, o.frames, r);
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto shot = std::make_shared<ShotOptions>();
  auto look = std::make_shared<LookOptions>();
  auto options = std::make_shared<RenderOptions>();
  CLI::App* command = app.add_subcommand(
      "render", "render a planned shot directory, or plan a script into -o and render it, to <shot>.####.exr");
  add_shot_options(*command, *shot);
  command->get_option("SCRIPT")->description("a planned shot directory (mien plan), or a script file (docs/script.md)");
  command->get_option("-o")->required(false)->description("output directory, with a script");
  add_look_options(*command, *look);
  command->add_option("--threads", options->threads, "worker threads (0: all cores); frames are identical for any")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--force", options->force, "render the range's frames even where they are already rendered");
  command->add_option("--progress", options->progress, "text (one line a frame) or json (one object an event)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, ProgressFormat>{{"text", ProgressFormat::text},
                                                                                 {"json", ProgressFormat::json}}));
  return {command, [command, shot, look, options] { return run_render(*command, *shot, *look, *options); }};
}

}  // namespace mien::cli
