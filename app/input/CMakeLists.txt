# app/input: KeySinks (XTest with focus/panic/signal safety, null) and per-game keymaps (TOML).
add_library(saccade_input STATIC Keymap.cpp NullKeySink.cpp KeyGuard.cpp XTestKeySink.cpp)
target_link_libraries(saccade_input PUBLIC saccade_core PRIVATE saccade_x11 X11::X11 X11::Xtst PkgConfig::TOMLPP
  saccade_warnings)
