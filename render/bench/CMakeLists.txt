# mien_render_bench: Google Benchmark executable (not a test).
#   <build>/render/bench/mien_render_bench --benchmark_filter=Frame
add_executable(mien_render_bench render_bench.cpp)
target_link_libraries(mien_render_bench PRIVATE mien_render_film benchmark::benchmark TBB::tbb)
mien_warnings(mien_render_bench)
