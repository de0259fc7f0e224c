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

# fit-jumps on a perception log generated from the headless game (tests/agent/JumpLogSim.h).
set(MAKE_JUMP_LOG $<TARGET_FILE:saccade_make_jump_log>)
add_test(NAME cli/make_jump_log COMMAND ${MAKE_JUMP_LOG} ${WORK}/jumps.log)
add_test(NAME cli/make_jump_log_nojumps COMMAND ${MAKE_JUMP_LOG} ${WORK}/nojumps.log --no-jumps)
set_tests_properties(cli/make_jump_log cli/make_jump_log_nojumps PROPERTIES LABELS cli FIXTURES_SETUP jump_log)
file(WRITE ${WORK}/not_a_log.csv "t,x,y\n1,2,3\n")
saccade_cli_test(fit_jumps 0 "correlation press-height 9[0-9]" ${WORK}/physics.toml
  ${SACCADE} fit-jumps ${WORK}/jumps.log --out ${WORK}/physics.toml)
saccade_cli_test(fit_jumps_missing_log 2 "cannot open perception log" - ${SACCADE} fit-jumps /nonexistent/run.log --out ${WORK}/x.toml)
saccade_cli_test(fit_jumps_not_a_log 2 "not a saccade perception log" - ${SACCADE} fit-jumps ${WORK}/not_a_log.csv --out ${WORK}/x.toml)
saccade_cli_test(fit_jumps_no_jumps 2 "only 0 usable jumps" - ${SACCADE} fit-jumps ${WORK}/nojumps.log --out ${WORK}/x.toml)
saccade_cli_test(fit_jumps_unwritable_out 2 "cannot write physics file" - ${SACCADE} fit-jumps ${WORK}/jumps.log --out /nonexistent/dir/p.toml)
saccade_cli_test(fit_jumps_no_args 2 "log is required" - ${SACCADE} fit-jumps)
set_tests_properties(cli/fit_jumps cli/fit_jumps_no_jumps cli/fit_jumps_unwritable_out PROPERTIES FIXTURES_REQUIRED jump_log)
# CNN: train-cnn, collect-patches and cnn-bench bad inputs (one line, exit 2), and a short training
# run on the shipped check patches.
set(CNN_FX ${WORK}/cnn_fixtures)
add_test(NAME cli/cnn_fixtures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_cnn_fixtures.sh ${CNN_FX})
set_tests_properties(cli/cnn_fixtures PROPERTIES LABELS cli FIXTURES_SETUP cnn_fx)
saccade_cli_test(train_cnn_missing_patches 2 "cannot open patch file" - ${SACCADE} train-cnn /nonexistent/p.bin -o ${WORK}/w.bin)
saccade_cli_test(train_cnn_not_a_patch_file 2 "not a usable patch file: bad magic" - ${SACCADE} train-cnn ${CNN_FX}/garbage.bin -o ${WORK}/w.bin)
saccade_cli_test(train_cnn_bad_epochs 2 "epochs" - ${SACCADE} train-cnn ${CNN_FX}/garbage.bin -o ${WORK}/w.bin --epochs 0)
saccade_cli_test(train_cnn_bad_split 2 "split" - ${SACCADE} train-cnn ${CNN_FX}/garbage.bin -o ${WORK}/w.bin --split frames)
saccade_cli_test(train_cnn_missing_init 2 "cannot open patch file" - ${SACCADE} train-cnn /nonexistent/p.bin -o ${WORK}/w.bin --init /nonexistent/w.bin)
saccade_cli_test(collect_patches_bad_game 2 "game" - ${SACCADE} collect-patches --game pong -o ${WORK}/p.bin)
saccade_cli_test(collect_patches_unwritable 2 "cannot write patch file" - ${SACCADE} collect-patches --games 1 -o /nonexistent/dir/p.bin)
saccade_cli_test(collect_patches_no_output 2 "output" - ${SACCADE} collect-patches --games 1)
saccade_cli_test(cnn_bench_garbage_weights 2 "not a usable CNN weights file: bad magic" - ${SACCADE} cnn-bench --weights ${CNN_FX}/garbage.bin)
saccade_cli_test(cnn_bench_wrong_shape 2 "shape mismatch: file has patch 30, conv1 6x5x5" - ${SACCADE} cnn-bench --weights ${CNN_FX}/wrong_shape.bin)
saccade_cli_test(cnn_bench_truncated 2 "truncated" - ${SACCADE} cnn-bench --weights ${CNN_FX}/truncated.bin)
saccade_cli_test(cnn_bench_missing 2 "cannot open CNN weights file" - ${SACCADE} cnn-bench --weights /nonexistent/cnn.bin)
saccade_cli_test(cnn_bench 0 "max \\|gpu - cpu\\|" - ${SACCADE} cnn-bench --samples 200 --reps 1 --set vision.width=256 --set vision.height=64)
set_tests_properties(cli/train_cnn_not_a_patch_file cli/train_cnn_bad_epochs cli/train_cnn_bad_split
  cli/cnn_bench_garbage_weights cli/cnn_bench_wrong_shape cli/cnn_bench_truncated PROPERTIES FIXTURES_REQUIRED cnn_fx)
set(CNN_CHECK ${PROJECT_SOURCE_DIR}/tests/data/rooftop_cnn_check.bin)
set(CNN_SHIPPED ${PROJECT_SOURCE_DIR}/assets/rooftop/cnn.bin)
if(EXISTS ${CNN_CHECK})
  saccade_cli_test(train_cnn_short 0 "test accuracy" ${WORK}/cnn_short.bin
    ${SACCADE} train-cnn ${CNN_CHECK} -o ${WORK}/cnn_short.bin --epochs 2 --batch 10 --seed 3)
  saccade_cli_test(train_cnn_unwritable 2 "cannot write CNN weights file" - ${SACCADE} train-cnn ${CNN_CHECK} -o /nonexistent/dir/w.bin)
endif()
if(EXISTS ${CNN_SHIPPED})
  saccade_cli_test(cnn_bench_shipped_weights 0 "cpu classifyPoints" - ${SACCADE} cnn-bench --weights ${CNN_SHIPPED} --samples 100 --reps 1 --backend cpu)
endif()

# dump-frames (the debugger's PNG-frame recordings) and the top-level debugger options.
saccade_cli_test(dump_frames 0 "wrote 3 frames" ${WORK}/dumped/meta.json ${SACCADE} dump-frames --frames 3 -o ${WORK}/dumped)
saccade_cli_test(dump_frames_needs_out 2 "--out" - ${SACCADE} dump-frames --frames 3)
saccade_cli_test(debugger_bad_backend 2 "backend" - ${SACCADE} --backend nope)
