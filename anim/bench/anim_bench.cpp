// Animation-side costs per character and per frame (results: docs/BENCHMARKS.md).
#include "anim/base/data_path.h"
#include "anim/face/character.h"
#include "anim/script/script.h"
#include "anim/timeline/timeline.h"

#include <benchmark/benchmark.h>

namespace mien::anim {
namespace {

const Character& character() {
  static const Character c = load_character(MIEN_DEFAULT_CHARACTER_GLTF, MIEN_DEFAULT_CHARACTER_KEYPOINTS);
  return c;
}

ExpressionRig rig() { return load_expression_rig(data_path("anim/expression/data/expression_rig.json")); }

// Sibson coordinates of every skin vertex in both regions: once per character.
void BM_FaceDeformerSetup(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(FaceDeformer(character()));
}
BENCHMARK(BM_FaceDeformerSetup)->Unit(benchmark::kMillisecond);

// Eqs. 3-17 and DFFD for one frame.
void BM_FacePose(benchmark::State& state) {
  const FaceAnimator animator(character(), rig());
  FrameState frame{};
  frame.simple_au = {0.3, 0.5, 0.2, 0.4, 0.1};
  frame.lip = {0.5, 0.6};
  frame.speech_weight = 0.7;
  for (auto _ : state) benchmark::DoNotOptimize(animator.pose(frame));
}
BENCHMARK(BM_FacePose)->Unit(benchmark::kMicrosecond);

// Analysis, pinyin, speech synthesis and frame states of the demo script.
void BM_PlanDemoTimeline(benchmark::State& state) {
  const Script script = load_script(data_path("scenes/demo.script"));
  for (auto _ : state) benchmark::DoNotOptimize(plan_timeline(script));
}
BENCHMARK(BM_PlanDemoTimeline)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mien::anim

BENCHMARK_MAIN();
