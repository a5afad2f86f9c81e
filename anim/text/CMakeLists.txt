# anim/text: UTF-8, segmentation into Hanzi/Latin/pause runs, Hanzi -> numbered pinyin.
# The character table is generated at build time from the installed Debian package
# golang-github-mozillazg-go-pinyin-dev (MIT); no copy of it is committed.
set(MIEN_GO_PINYIN_DICT "/usr/share/gocode/src/github.com/mozillazg/go-pinyin/pinyin_dict.go"
    CACHE FILEPATH "go-pinyin's pinyin_dict.go (apt: golang-github-mozillazg-go-pinyin-dev)")
if(NOT EXISTS "${MIEN_GO_PINYIN_DICT}")
  message(FATAL_ERROR "${MIEN_GO_PINYIN_DICT} not found: apt-get install golang-github-mozillazg-go-pinyin-dev")
endif()

add_executable(mien_pinyin_table_gen tools/pinyin_table_gen.cpp)
mien_warnings(mien_pinyin_table_gen)
set(MIEN_PINYIN_TABLE "${CMAKE_CURRENT_BINARY_DIR}/generated/pinyin_table.inc")
add_custom_command(
  OUTPUT "${MIEN_PINYIN_TABLE}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/generated"
  COMMAND mien_pinyin_table_gen "${MIEN_GO_PINYIN_DICT}" "${MIEN_PINYIN_TABLE}"
  DEPENDS mien_pinyin_table_gen "${MIEN_GO_PINYIN_DICT}"
  COMMENT "Generating the pinyin table from go-pinyin"
  VERBATIM)

add_library(mien_anim_text utf8.cpp pinyin.cpp segment.cpp "${MIEN_PINYIN_TABLE}")
target_include_directories(mien_anim_text PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(mien_anim_text PUBLIC mien_anim_base)
mien_warnings(mien_anim_text)

# Trains anim/text/data/polyphone_context.tsv from the CPP dev data's train split.
add_executable(mien_polyphone_train tools/polyphone_train.cpp)
target_link_libraries(mien_polyphone_train PRIVATE mien_anim_text)
mien_warnings(mien_polyphone_train)
# Prints first-reading / majority / context-table accuracy on the tune and held-out splits.
add_executable(mien_polyphone_eval tools/polyphone_eval.cpp)
target_link_libraries(mien_polyphone_eval PRIVATE mien_anim_text)
mien_warnings(mien_polyphone_eval)
