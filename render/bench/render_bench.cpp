// Per-frame cost of the render path on a ~1000-triangle procedural mesh (icosphere, 1280
// triangles) deformed every frame. Environment: MIEN_BENCH_PNG=<file> writes the last preview
// frame through the default OCIO view, to look at.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <random>

#include "render/color/color.h"
#include "render/film/contact_sheet.h"
#include "render/film/denoiser.h"
#include "render/film/renderer.h"
#include "render/subdiv/procedural.h"

namespace mien::render {
namespace {

MaterialLibrary bench_looks() {
  MaterialLibrary lib;
  lib.add({"skin", {0.52f, 0.34f, 0.26f}, 0.5f, 0.028f});
  return lib;
}

SceneDescription bench_scene(const ProceduralMesh& mesh) {
  return SceneDescription::load(SceneDescription::default_path())
      .fitted_to_subject(bounds_of(mesh.positions));
}

void BM_SubdivEvaluate(benchmark::State& state) {
  const auto mesh = icosphere(3);  // 1280 triangles
  Subdivider sub(mesh.topology, static_cast<int>(state.range(0)));
  RefinedFrame out;
  const auto p = wobble(mesh.positions, 1);
  for (auto _ : state) {
    sub.evaluate(p, out);
    benchmark::DoNotOptimize(out.positions.data());
  }
  state.counters["refined_tris"] = static_cast<double>(sub.refined_topology().triangles.size());
}
BENCHMARK(BM_SubdivEvaluate)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_EmbreeUpdate(benchmark::State& state) {
  const auto mesh = icosphere(3);
  Subdivider sub(mesh.topology, 2);
  RefinedFrame out;
  sub.evaluate(mesh.positions, out);
  EmbreeScene scene(sub.refined_topology());
  for (auto _ : state) scene.update(out.positions);
}
BENCHMARK(BM_EmbreeUpdate)->Unit(benchmark::kMillisecond);

// Rebuild (arg 1 = 0) against refit (1) of the BVH after the mesh moved, on a dense mesh: an
// icosphere of 5120 triangles refined to level arg 0 (2: 82k, 3: 328k triangles; the ICT head
// traces 188k at preview, 753k at film).
void BM_EmbreeUpdateDense(benchmark::State& state) {
  const auto mesh = icosphere(4);
  Subdivider sub(mesh.topology, static_cast<int>(state.range(0)));
  RefinedFrame out;
  EmbreeScene scene(sub.refined_topology(), state.range(1) ? BvhUpdate::refit : BvhUpdate::rebuild);
  int frame = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sub.evaluate(wobble(mesh.positions, frame++), out);
    state.ResumeTiming();
    scene.update(out.positions);
  }
  state.counters["refined_tris"] = static_cast<double>(sub.refined_topology().triangles.size());
}
BENCHMARK(BM_EmbreeUpdateDense)->Args({2, 0})->Args({2, 1})->Args({3, 0})->Args({3, 1})->Unit(benchmark::kMillisecond);

// A whole preview frame of the dense mesh moving from frame to frame, BVH rebuilt (arg 0) or
// refitted (1): a refit saves update time but traces a looser tree.
void BM_FrameDense(benchmark::State& state) {
  const auto mesh = icosphere(4);
  RenderPreset preset = preset_by_name("preview");
  preset.subdiv_min_triangles = 300000;  // level 2 of 5120 triangles: 82k, like a dense head
  Renderer renderer(mesh.topology, bench_looks(), bench_scene(mesh), preset,
                    state.range(0) ? BvhUpdate::refit : BvhUpdate::rebuild);
  int frame = 0;
  double geometry = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.render(wobble(mesh.positions, frame), frame));
    geometry += renderer.last_timings().geometry_seconds;
    ++frame;
  }
  state.counters["geometry_ms"] = 1e3 * geometry / std::max(frame, 1);
}
BENCHMARK(BM_FrameDense)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

// Whole frame at the preview preset: subdivide, update BVH, path trace.
void BM_FramePreview(benchmark::State& state) {
  const auto mesh = icosphere(3);
  const RenderPreset preset = preset_by_name("preview");
  Renderer renderer(mesh.topology, bench_looks(), bench_scene(mesh), preset);
  int frame = 0;
  FrameImage last;
  for (auto _ : state) {
    last = renderer.render(wobble(mesh.positions, frame), frame);
    ++frame;
  }
  state.counters["spp"] = preset.samples_per_pixel;
  state.counters["width"] = preset.width;
  state.counters["height"] = preset.height;
  state.counters["level"] = subdiv_level_for(preset, mesh.topology.triangles.size());
  if (const char* png = std::getenv("MIEN_BENCH_PNG")) {
    ColorConfig config(ColorConfig::default_path());
    write_png_8bit(png, last.width, last.height,
                   to_display_8bit(last, config.display_processor(kDefaultDisplay, kDefaultView)));
  }
}
BENCHMARK(BM_FramePreview)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

// The film denoiser on an arg 0 x arg 1 frame: two noisy halves of a shaded gradient, an
// albedo step and a normal step (its cost does not depend on the values: every pixel weighs
// every offset of its window).
void BM_Denoise(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> a(3 * n), b(3 * n), albedo(3 * n), normal(3 * n), depth(n, 2.0f), alpha(n, 1.0f);
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  for (std::size_t i = 0; i < n; ++i) {
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    const float base = x < w / 2 ? 0.3f : 0.5f, shading = 0.6f + 0.3f * static_cast<float>(y) / h;
    for (int c = 0; c < 3; ++c) {
      albedo[3 * i + c] = base;
      normal[3 * i + c] = c == 2 ? 1.0f : 0.0f;
      a[3 * i + c] = base * shading + noise(rng);
      b[3 * i + c] = base * shading + noise(rng);
    }
    if (y < h / 2) normal[3 * i] = 0.6f, normal[3 * i + 2] = 0.8f;
  }
  const DenoiserInput in{
      .width = w, .height = h, .half_a = a, .half_b = b, .albedo = albedo, .normal = normal, .depth = depth, .alpha = alpha};
  for (auto _ : state) {
    DenoiserOutput out = denoise(in);
    benchmark::DoNotOptimize(out.colour.data());
  }
}
BENCHMARK(BM_Denoise)->Args({480, 270})->Args({1920, 1080})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace mien::render

BENCHMARK_MAIN();
