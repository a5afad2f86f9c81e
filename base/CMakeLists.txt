# mien_base: the foundation under anim/ and render/ (and mien/), depending on nothing of the
# project: the input error the CLI prints as one line, reading whole files, TSV tables and JSON
# (with the line of a syntax error), the atomic writer (temporary + rename), the OBJ writer and the location of
# the method's data files.
add_library(mien_base INTERFACE)
target_include_directories(mien_base INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_base INTERFACE nlohmann_json::nlohmann_json Imath::Imath)
target_compile_definitions(mien_base INTERFACE MIEN_DATA_DIR="${MIEN_DATA_DIR}")
