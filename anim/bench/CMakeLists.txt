# Google Benchmark of the animation side; not a test (docs/BENCHMARKS.md).
add_executable(mien_anim_bench anim_bench.cpp)
target_link_libraries(mien_anim_bench PRIVATE mien_anim_timeline benchmark::benchmark)
target_compile_definitions(mien_anim_bench PRIVATE
  MIEN_DEFAULT_CHARACTER_GLTF="${MIEN_DEFAULT_CHARACTER_GLTF}"
  MIEN_DEFAULT_CHARACTER_KEYPOINTS="${MIEN_DEFAULT_CHARACTER_KEYPOINTS}")
add_dependencies(mien_anim_bench mien_default_character)
mien_warnings(mien_anim_bench)
