# mien_render_integrator: deterministic path tracer (diffuse + dual-lobe GGX, random-walk subsurface, NEE with MIS, RR) and its Owen-scrambled Sobol sampler.
add_library(mien_render_integrator STATIC path_tracer.cpp pixel_filter.cpp sampler.cpp subsurface.cpp)
target_include_directories(mien_render_integrator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_render_integrator PUBLIC mien_render_scene PRIVATE mien_base TBB::tbb)
mien_warnings(mien_render_integrator)
