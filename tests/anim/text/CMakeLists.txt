add_executable(mien_anim_text_tests text_test.cpp words_test.cpp spoken_test.cpp normalise_test.cpp english_test.cpp)
target_link_libraries(mien_anim_text_tests PRIVATE mien_anim_text GTest::gtest_main)
mien_warnings(mien_anim_text_tests)
gtest_discover_tests(mien_anim_text_tests)

# Held-out polyphones that only the context model reads right (issue 11).
add_executable(mien_anim_held_out_polyphone_test held_out_polyphone_test.cpp)
target_link_libraries(mien_anim_held_out_polyphone_test PRIVATE mien_anim_text GTest::gtest_main)
mien_warnings(mien_anim_held_out_polyphone_test)
gtest_discover_tests(mien_anim_held_out_polyphone_test)

# The polyphone trainer: the held-out lines choose nothing; its out-of-fold readings (docs/text.md).
add_test(NAME anim.text.PolyphoneTrainerLeavesTheHeldOutLinesAlone
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/polyphone_train_test.sh" "$<TARGET_FILE:mien_polyphone_train>"
                 "${CMAKE_CURRENT_BINARY_DIR}/polyphone_train")
