include(GoogleTest)
foreach(area base anim/script anim/text anim/emotion anim/speech anim/lips anim/face anim/expression anim/dffd
             anim/timeline anim/exporters render mien e2e farm)
  add_subdirectory(${area})
endforeach()
if(MIEN_FUZZ)
  add_subdirectory(fuzz)
endif()
