# Google Benchmark of the animation side; not a test (docs/BENCHMARKS.md).
add_executable(mien_anim_bench anim_bench.cpp)
target_link_libraries(mien_anim_bench PRIVATE mien_anim_face_builders mien_anim_timeline benchmark::benchmark)
mien_use_default_character(mien_anim_bench)
mien_warnings(mien_anim_bench)
