# app/capture: FrameSources. saccade_x11 is the shared Xlib connection + error policy (also used by
# app/input); saccade_capture adds X11 window capture (MIT-SHM) and recording playback.
add_library(saccade_x11 STATIC X11Connection.cpp)
target_link_libraries(saccade_x11 PUBLIC saccade_core X11::X11 PRIVATE saccade_warnings)

add_library(saccade_capture STATIC X11WindowSource.cpp RecordingSource.cpp)
target_link_libraries(saccade_capture PUBLIC saccade_core saccade_record saccade_x11 PRIVATE X11::Xext saccade_warnings)
