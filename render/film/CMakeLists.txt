# mien_render_film: EXR/PNG output (atomic temp + rename), contact sheets, and the Renderer
# facade that composes subdiv -> scene -> integrator for the executable.
add_library(mien_render_film STATIC image_file.cpp exr_writer.cpp contact_sheet.cpp caption_font.cpp renderer.cpp denoiser.cpp)
target_include_directories(mien_render_film PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_render_film PUBLIC mien_render_integrator mien_render_color mien_base
                      PRIVATE OpenImageIO::OpenImageIO Freetype::Freetype TBB::tbb)
# Contact-sheet captions: a font with Hanzi and Latin (fonts-wqy-microhei, cmake/install-deps.sh).
set(MIEN_CAPTION_FONT "/usr/share/fonts/truetype/wqy/wqy-microhei.ttc" CACHE FILEPATH "Font of contact-sheet captions")
target_compile_definitions(mien_render_film PRIVATE MIEN_CAPTION_FONT="${MIEN_CAPTION_FONT}")
mien_warnings(mien_render_film)

# Image-diff regression (idiff's thresholds plus blur and mean bias), for `mien compare` and
# the reference tests (docs/TESTING.md).
add_library(mien_render_image_compare STATIC image_compare.cpp)
target_include_directories(mien_render_image_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_render_image_compare PUBLIC OpenImageIO::OpenImageIO)
mien_warnings(mien_render_image_compare)
