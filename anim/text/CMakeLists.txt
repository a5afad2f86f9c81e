# anim/text: UTF-8, segmentation into Hanzi/Latin/pause runs, Hanzi -> numbered pinyin.
# The character table is generated at build time from the installed Debian package
# golang-github-mozillazg-go-pinyin-dev (MIT); no copy of it is committed.
set(MIEN_GO_PINYIN_DICT "/usr/share/gocode/src/github.com/mozillazg/go-pinyin/pinyin_dict.go"
    CACHE FILEPATH "go-pinyin's pinyin_dict.go (apt: golang-github-mozillazg-go-pinyin-dev)")
if(NOT EXISTS "${MIEN_GO_PINYIN_DICT}")
  message(FATAL_ERROR "${MIEN_GO_PINYIN_DICT} not found: apt-get install golang-github-mozillazg-go-pinyin-dev")
endif()

mien_generator(mien_pinyin_table_gen SOURCES tools/pinyin_table_gen.cpp INCLUDE "${PROJECT_SOURCE_DIR}")
set(MIEN_PINYIN_TABLE "${CMAKE_CURRENT_BINARY_DIR}/generated/pinyin_table.inc")
add_custom_command(
  OUTPUT "${MIEN_PINYIN_TABLE}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/generated"
  COMMAND mien_pinyin_table_gen "${MIEN_GO_PINYIN_DICT}" "${MIEN_PINYIN_TABLE}"
  DEPENDS mien_pinyin_table_gen "${MIEN_GO_PINYIN_DICT}"
  COMMENT "Generating the pinyin table from go-pinyin"
  VERBATIM)

# The word lexicon (words.h): jieba's dictionary for the words and their frequencies (Debian
# package python3-jieba, MIT), Rime's Terra Pinyin for phrase readings (rime-data-terra-pinyin,
# CC-BY-SA 3.0) and Luna Pinyin for toneless mainland ones (rime-data-luna-pinyin, LGPL-3), their
# traditional characters made simplified by OpenCC (libopencc-dev), and pinyin-pro's dictionary for
# mainland ones with tones (npm @pinyin-pro/data, ISC). None of it is committed.
set(MIEN_JIEBA_DICT "/usr/lib/python3/dist-packages/jieba/dict.txt"
    CACHE FILEPATH "jieba's dict.txt (apt: python3-jieba)")
set(MIEN_TERRA_PINYIN_DICT "/usr/share/rime-data/terra_pinyin.dict.yaml"
    CACHE FILEPATH "Rime's terra_pinyin.dict.yaml (apt: rime-data-terra-pinyin)")
set(MIEN_LUNA_PINYIN_DICT "/usr/share/rime-data/luna_pinyin.dict.yaml"
    CACHE FILEPATH "Rime's luna_pinyin.dict.yaml (apt: rime-data-luna-pinyin)")
set(MIEN_PINYIN_PRO_DICT "${PROJECT_SOURCE_DIR}/.deps/npm/node_modules/@pinyin-pro/data/json/complete.json"
    CACHE FILEPATH "pinyin-pro's complete.json (npm: @pinyin-pro/data, installed by cmake/install-deps.sh)")
foreach(_mien_dict MIEN_JIEBA_DICT MIEN_TERRA_PINYIN_DICT MIEN_LUNA_PINYIN_DICT MIEN_PINYIN_PRO_DICT)
  if(NOT EXISTS "${${_mien_dict}}")
    message(FATAL_ERROR "${${_mien_dict}} not found: run cmake/install-deps.sh")
  endif()
endforeach()
find_package(PkgConfig REQUIRED)
pkg_check_modules(MIEN_OPENCC REQUIRED IMPORTED_TARGET opencc)
mien_generator(mien_lexicon_gen SOURCES tools/lexicon_gen.cpp LINK PkgConfig::MIEN_OPENCC INCLUDE "${PROJECT_SOURCE_DIR}")
set(MIEN_LEXICON "${CMAKE_CURRENT_BINARY_DIR}/generated/lexicon.inc")
add_custom_command(
  OUTPUT "${MIEN_LEXICON}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/generated"
  COMMAND mien_lexicon_gen "${MIEN_JIEBA_DICT}" "${MIEN_TERRA_PINYIN_DICT}" "${MIEN_LUNA_PINYIN_DICT}" "${MIEN_PINYIN_PRO_DICT}" "${MIEN_LEXICON}"
  DEPENDS mien_lexicon_gen "${MIEN_JIEBA_DICT}" "${MIEN_TERRA_PINYIN_DICT}" "${MIEN_LUNA_PINYIN_DICT}" "${MIEN_PINYIN_PRO_DICT}"
  COMMENT "Generating the word lexicon from jieba, Terra Pinyin, Luna Pinyin and pinyin-pro"
  VERBATIM)

add_library(mien_anim_text utf8.cpp pinyin.cpp segment.cpp words.cpp spoken.cpp english.cpp text_models.cpp "${MIEN_PINYIN_TABLE}" "${MIEN_LEXICON}")
target_include_directories(mien_anim_text PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(mien_anim_text PUBLIC mien_anim_base)
mien_warnings(mien_anim_text)

# Trains anim/text/data/polyphone_weights.tsv from the CPP dev data's train split.
add_executable(mien_polyphone_train tools/polyphone_train.cpp)
target_link_libraries(mien_polyphone_train PRIVATE mien_anim_text)
mien_warnings(mien_polyphone_train)
# Prints first-reading / majority / shipped-reader accuracy on the tune and held-out splits.
add_executable(mien_polyphone_eval tools/polyphone_eval.cpp)
target_link_libraries(mien_polyphone_eval PRIVATE mien_anim_text)
mien_warnings(mien_polyphone_eval)
