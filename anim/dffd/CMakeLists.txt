add_library(mien_anim_dffd sibson_coordinates.cpp face_deformer.cpp)
target_link_libraries(mien_anim_dffd PUBLIC mien_anim_base mien_anim_face Imath::Imath
                      PRIVATE CGAL::CGAL)
mien_warnings(mien_anim_dffd)
