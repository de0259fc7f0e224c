# CLI tests: the real `saccade` binary, its exit codes (0 ok, 1 runtime, 2 usage/input) and its
# one-line errors; validation layers on. Label: cli.
set(SACCADE $<TARGET_FILE:saccade>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(WORK ${CMAKE_CURRENT_BINARY_DIR})

# saccade_cli_test(NAME RC PATTERN OUTPUT-FILE|- args...)
function(saccade_cli_test name rc pattern file)
  add_test(NAME cli/${name} COMMAND ${EXPECT} ${rc} "${pattern}" ${file} -- ${ARGN} WORKING_DIRECTORY ${WORK})
  set_tests_properties(cli/${name} PROPERTIES LABELS cli ENVIRONMENT "SACCADE_VALIDATION=1")
endfunction()

file(WRITE ${WORK}/not_an_image.png "this is text, not a PNG\n")

saccade_cli_test(help 0 "gpu-info" - ${SACCADE} --help)
saccade_cli_test(subcommand_help 0 "--gaze" - ${SACCADE} foveate --help)
saccade_cli_test(unknown_subcommand 2 "" - ${SACCADE} no-such-command)
saccade_cli_test(gpu_info 0 "device: " ${WORK}/gpu.json ${SACCADE} gpu-info --all --json ${WORK}/gpu.json)
saccade_cli_test(gpu_info_device_filter_matches_nothing 2 "SACCADE_DEVICE='zz-none' matches no Vulkan device"
  - env SACCADE_DEVICE=zz-none ${SACCADE} gpu-info)
saccade_cli_test(gpu_info_no_vulkan_driver 2 "no (usable )?Vulkan (driver|device)"
  - env VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json ${SACCADE} gpu-info)
saccade_cli_test(demo 0 "fovea max" ${WORK}/demo.png ${SACCADE} demo --steps 2 --save ${WORK}/demo.png)
saccade_cli_test(foveate 0 "wrote" ${WORK}/fovea.png ${SACCADE} foveate ${WORK}/demo.png --gaze 100,50 -o ${WORK}/fovea.png)
saccade_cli_test(foveate_cpu 0 "wrote" ${WORK}/fovea_cpu.png
  ${SACCADE} foveate ${WORK}/demo.png --backend cpu --set fovea.angle_deg=4 -o ${WORK}/fovea_cpu.png)
saccade_cli_test(foveate_missing_file 2 "cannot open image file" - ${SACCADE} foveate /nonexistent/in.png -o ${WORK}/x.png)
saccade_cli_test(foveate_not_an_image 2 "not a readable image" - ${SACCADE} foveate ${WORK}/not_an_image.png -o ${WORK}/x.png)
saccade_cli_test(foveate_bad_gaze 2 "--gaze: expected X,Y" - ${SACCADE} foveate ${WORK}/demo.png --gaze 10 -o ${WORK}/x.png)
saccade_cli_test(foveate_bad_set 2 "outside" - ${SACCADE} foveate ${WORK}/demo.png --set fovea.levels=99 -o ${WORK}/x.png)
saccade_cli_test(foveate_unknown_param 2 "unknown parameter 'fovea.nope'" - ${SACCADE} foveate ${WORK}/demo.png --set fovea.nope=1 -o ${WORK}/x.png)
saccade_cli_test(foveate_bad_preset 2 "cannot open preset file" - ${SACCADE} foveate ${WORK}/demo.png --preset /nonexistent.toml -o ${WORK}/x.png)
saccade_cli_test(foveate_unwritable_output 2 "cannot write image" - ${SACCADE} foveate ${WORK}/demo.png -o /nonexistent/dir/out.png)
# The foveate tests read the demo's output image.
set_tests_properties(cli/foveate cli/foveate_cpu cli/foveate_not_an_image cli/foveate_bad_gaze cli/foveate_bad_set
  cli/foveate_unknown_param cli/foveate_bad_preset cli/foveate_unwritable_output PROPERTIES DEPENDS cli/demo)
set_tests_properties(cli/foveate cli/foveate_cpu cli/foveate_bad_gaze cli/foveate_bad_set cli/foveate_unknown_param
  cli/foveate_bad_preset cli/foveate_unwritable_output PROPERTIES FIXTURES_REQUIRED demo_png)
set_tests_properties(cli/demo PROPERTIES FIXTURES_SETUP demo_png)

# --- record / export / capture-bench (X11 under a private Xvfb, xvfb.sh; helper window from tests/capture)
set(WITH_WINDOW ${CMAKE_CURRENT_SOURCE_DIR}/with_window.sh)
set(TEST_WINDOW $<TARGET_FILE:saccade_test_window>)
set(XVFB ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh)
saccade_cli_test(record_help 0 "--window-id" - ${SACCADE} record --help)
saccade_cli_test(record_no_target 2 "say what to capture" - ${SACCADE} record -o ${WORK}/x.srec)
saccade_cli_test(record_bad_rect 2 "--rect: expected X,Y,W,H" - ${SACCADE} record --rect 1,2,3 -o ${WORK}/x.srec)
saccade_cli_test(record_no_display 2 "DISPLAY is not set" - env -u DISPLAY ${SACCADE} record --window game -o ${WORK}/x.srec)
saccade_cli_test(record_unreachable_display 2 "cannot open X display ':987'"
  - env DISPLAY=:987 ${SACCADE} record --window game -o ${WORK}/x.srec)
saccade_cli_test(record_unknown_window 2 "no visible window titled '\\*zz-no-such-game\\*'"
  - ${XVFB} ${SACCADE} record --window zz-no-such-game -o ${WORK}/x.srec)
saccade_cli_test(record_unknown_window_id 2 "no window 0x7ffff1"
  - ${XVFB} ${SACCADE} record --window-id 0x7ffff1 -o ${WORK}/x.srec)
saccade_cli_test(record_window_closed 0 "'Saccade CLI Game' was closed: recording ended" ${WORK}/closed.srec
  ${XVFB} ${WITH_WINDOW} ${TEST_WINDOW} 1.5 ${SACCADE} record --window "CLI Game" --seconds 30 -o ${WORK}/closed.srec
  --json ${WORK}/closed.json)
saccade_cli_test(record_rect 0 "recorded [0-9]+ frames" ${WORK}/rect.srec
  ${XVFB} ${WITH_WINDOW} ${TEST_WINDOW} 5 ${SACCADE} record --rect 20,30,320,120 --frames 20 -o ${WORK}/rect.srec)
saccade_cli_test(capture_bench 0 "xshm +320x120: capture median" ${WORK}/bench.json
  ${XVFB} ${WITH_WINDOW} ${TEST_WINDOW} 10 ${SACCADE} capture-bench --window "CLI Game" --frames 50 --json ${WORK}/bench.json)
saccade_cli_test(export_png 0 "exported [0-9]+ frames" ${WORK}/closed_png/frame_000000.png
  ${SACCADE} export ${WORK}/closed.srec --png ${WORK}/closed_png)
saccade_cli_test(export_truncated 0 "truncated at byte [0-9]+ \\(frame [0-9]+\\): read [0-9]+ intact frames"
  ${WORK}/cut_png/frame_000000.png sh -c "head -c 400000 ${WORK}/closed.srec > ${WORK}/cut.srec && ${SACCADE} export ${WORK}/cut.srec --png ${WORK}/cut_png")
saccade_cli_test(export_missing 2 "/nonexistent.srec: cannot open recording" - ${SACCADE} export /nonexistent.srec --png ${WORK}/none)
saccade_cli_test(export_not_a_recording 2 "not a Saccade recording" - ${SACCADE} export ${WORK}/not_an_image.png --png ${WORK}/none)
saccade_cli_test(export_nothing_to_write 2 "say what to write" - ${SACCADE} export ${WORK}/closed.srec)
set_tests_properties(cli/record_window_closed PROPERTIES FIXTURES_SETUP closed_srec)
set_tests_properties(cli/export_png cli/export_truncated cli/export_nothing_to_write PROPERTIES FIXTURES_REQUIRED closed_srec)
find_program(FFMPEG ffmpeg)
if(NOT FFMPEG)
  saccade_cli_test(export_video_without_ffmpeg 2 "ffmpeg is not installed" - ${SACCADE} export ${WORK}/closed.srec --video ${WORK}/x.mp4)
endif()
add_test(NAME cli/record_disk_full COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/disk_full.sh ${EXPECT} ${WITH_WINDOW} ${TEST_WINDOW} ${SACCADE})
set_tests_properties(cli/record_disk_full PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
saccade_cli_test(record_sigint 0 "closed intact: exported [1-9][0-9]* frames" ${WORK}/sigint.srec
  ${XVFB} ${WITH_WINDOW} ${TEST_WINDOW} 10 ${CMAKE_CURRENT_SOURCE_DIR}/sigint_record.sh ${SACCADE} ${WORK}/sigint.srec)
