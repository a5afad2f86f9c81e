# mien_render_scene: camera, area light, environment (gradient or importance-sampled map), materials and their maps and cutouts, presets, the Embree scene, tangent frames for normal maps, the backdrop.
add_library(mien_render_scene STATIC scene_description.cpp material.cpp preset.cpp embree_scene.cpp texture.cpp
            environment.cpp cutout.cpp tangents.cpp backdrop.cpp)
target_include_directories(mien_render_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_render_scene PUBLIC mien_render_subdiv mien_render_color Imath::Imath embree
                      PRIVATE mien_base OpenImageIO::OpenImageIO)
mien_warnings(mien_render_scene)
