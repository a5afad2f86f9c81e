# anim/: script -> text -> emotion -> speech -> lips -> face -> dffd -> timeline.
# Each stage is its own library and depends only on the stages before it in the flow.
add_subdirectory(base)
add_subdirectory(script)
add_subdirectory(text)
add_subdirectory(emotion)
add_subdirectory(speech)
add_subdirectory(lips)
add_subdirectory(face)
add_subdirectory(dffd)
add_subdirectory(timeline)
