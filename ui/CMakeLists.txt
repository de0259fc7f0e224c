# ui/: the ImGui debugger (issue 6). One panel per file; DebuggerApp owns the window (GLFW + OpenGL3:
# ImGui 1.86's Vulkan backend cannot show user textures; Vulkan stays for all compute).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)

add_library(saccade_ui STATIC DebuggerApp.cpp FrameView.cpp ParamPanel.cpp Controls.cpp Plots.cpp Inspector.cpp
  Timeline.cpp Widgets.cpp)
target_include_directories(saccade_ui PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/app)
target_include_directories(saccade_ui SYSTEM PRIVATE ${IMGUI_INCLUDEDIR} ${IMGUI_INCLUDEDIR}/backends)
target_link_libraries(saccade_ui PUBLIC saccade_session PRIVATE PkgConfig::IMGUI glfw OpenGL::GL saccade_warnings)
