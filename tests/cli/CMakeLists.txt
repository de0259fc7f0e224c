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

# agent-info: the plugin loader through the real binary (test plugins from tests/agent).
saccade_cli_test(agent_info 0 "plugin testgood \\(game rooftop\\).*" -
  ${SACCADE} agent-info $<TARGET_FILE:saccade_test_plugin_good_v1>)
saccade_cli_test(agent_info_abi_mismatch 2 "ABI version 999, host speaks 1$" -
  ${SACCADE} agent-info $<TARGET_FILE:saccade_test_plugin_abi999>)
saccade_cli_test(agent_info_no_entry 2 "no saccade_agent_entry symbol" -
  ${SACCADE} agent-info $<TARGET_FILE:saccade_test_plugin_noentry>)
saccade_cli_test(agent_info_not_a_library 2 "cannot load" - ${SACCADE} agent-info ${WORK}/not_an_image.png.so)
saccade_cli_test(agent_info_unknown_name 2 "libsaccade_agent_nosuch.so not found" - ${SACCADE} agent-info nosuch)
file(WRITE ${WORK}/not_an_image.png.so "not an ELF file\n")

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
saccade_cli_test(collect_patches_pipeline_samples 0 "other [0-9]+ \\([1-9][0-9]* of them the pipeline's samples\\)" ${WORK}/p_ps.bin
  ${SACCADE} collect-patches --games 1 --max-frames 24 --every 12 --pipeline-samples 8 -o ${WORK}/p_ps.bin)
saccade_cli_test(cnn_bench_garbage_weights 2 "not a usable CNN weights file: bad magic" - ${SACCADE} cnn-bench --weights ${CNN_FX}/garbage.bin)
saccade_cli_test(cnn_bench_wrong_shape 2 "shape mismatch: file \\(version 1\\) has patch 30, conv1 6x5x5" - ${SACCADE} cnn-bench --weights ${CNN_FX}/wrong_shape.bin)
saccade_cli_test(cnn_bench_truncated 2 "truncated" - ${SACCADE} cnn-bench --weights ${CNN_FX}/truncated.bin)
# bench --kernels: every dispatch timed (a timestamp after each; the indirect Hough vote included).
saccade_cli_test(bench_kernels 0 "hough_vote +[0-9.]+ ms" ${WORK}/bench_kernels.json
  ${SACCADE} bench --game rooftop --frames 2 --preset eval --kernels --json ${WORK}/bench_kernels.json)
saccade_cli_test(cnn_bench_missing 2 "cannot open CNN weights file" - ${SACCADE} cnn-bench --weights /nonexistent/cnn.bin)
saccade_cli_test(cnn_bench 0 "max \\|gpu - cpu\\|" - ${SACCADE} cnn-bench --samples 200 --reps 1 --set vision.width=256 --set vision.height=64)
set_tests_properties(cli/train_cnn_not_a_patch_file cli/train_cnn_bad_epochs cli/train_cnn_bad_split
  cli/cnn_bench_garbage_weights cli/cnn_bench_wrong_shape cli/cnn_bench_truncated PROPERTIES FIXTURES_REQUIRED cnn_fx)
saccade_cli_test(cnn_bench_wrong_count_v2 2 "shape mismatch: file \\(version 2\\) has patch 30, conv1 10x5x5, conv2 8x4x4" - ${SACCADE} cnn-bench --weights ${CNN_FX}/wrong_count_v2.bin)
set_tests_properties(cli/cnn_bench_wrong_count_v2 PROPERTIES FIXTURES_REQUIRED cnn_fx)
set(CNN_CHECK ${PROJECT_SOURCE_DIR}/tests/data/rooftop_cnn_check.bin)
set(CNN_SHIPPED ${PROJECT_SOURCE_DIR}/assets/rooftop/cnn.bin)
if(EXISTS ${CNN_CHECK})
  saccade_cli_test(train_cnn_short 0 "test accuracy" ${WORK}/cnn_short.bin
    ${SACCADE} train-cnn ${CNN_CHECK} -o ${WORK}/cnn_short.bin --epochs 2 --batch 10 --seed 3)
  saccade_cli_test(train_cnn_no_output 2 "-o/--output is required" - ${SACCADE} train-cnn ${CNN_CHECK})
  saccade_cli_test(train_cnn_eval_only_needs_init 2 "--eval-only needs --init" - ${SACCADE} train-cnn ${CNN_CHECK} --eval-only)
  saccade_cli_test(train_cnn_init_corrupt 2 "not a usable CNN weights file" - ${SACCADE} train-cnn ${CNN_CHECK} -o ${WORK}/w.bin --init ${CNN_FX}/garbage.bin)
  set_tests_properties(cli/train_cnn_init_corrupt PROPERTIES FIXTURES_REQUIRED cnn_fx)
  # A wider net (--maps1/--maps2, weights file version 2) trains, and its file runs on both backends.
  saccade_cli_test(train_cnn_wide 0 "net 10/8 maps, 2352 parameters" ${WORK}/cnn_wide.bin
    ${SACCADE} train-cnn ${CNN_CHECK} -o ${WORK}/cnn_wide.bin --epochs 1 --batch 10 --seed 3 --maps1 10 --maps2 8)
  set_tests_properties(cli/train_cnn_wide PROPERTIES FIXTURES_SETUP cnn_wide)
  saccade_cli_test(cnn_bench_wide 0 "max \\|gpu - cpu\\|" - ${SACCADE} cnn-bench --weights ${WORK}/cnn_wide.bin --samples 200 --reps 1 --set vision.width=256 --set vision.height=64)
  set_tests_properties(cli/cnn_bench_wide PROPERTIES FIXTURES_REQUIRED cnn_wide)
  saccade_cli_test(train_cnn_maps_differ_from_init 2 "--maps1 10 --maps2 4 differ from --init's 10 and 8 maps" -
    ${SACCADE} train-cnn ${CNN_CHECK} -o ${WORK}/w.bin --init ${WORK}/cnn_wide.bin --maps2 4 --maps1 10)
  set_tests_properties(cli/train_cnn_maps_differ_from_init PROPERTIES FIXTURES_REQUIRED cnn_wide)
  saccade_cli_test(train_cnn_unwritable 2 "cannot write CNN weights file" - ${SACCADE} train-cnn ${CNN_CHECK} -o /nonexistent/dir/w.bin)
endif()
if(EXISTS ${CNN_SHIPPED} AND EXISTS ${CNN_CHECK})
  saccade_cli_test(train_cnn_eval_shipped 0 "test confusion matrix" - ${SACCADE} train-cnn ${CNN_CHECK} --eval-only --init ${CNN_SHIPPED} --split patch --test-fraction 0.5)
  # Several patch files are joined (40 + 40 patches); a bad second file is one error line.
  saccade_cli_test(train_cnn_two_files 0 "train-cnn: 80 patches" - ${SACCADE} train-cnn ${CNN_CHECK} ${CNN_CHECK} --eval-only --init ${CNN_SHIPPED} --split patch --test-fraction 0.5)
  saccade_cli_test(train_cnn_bad_second_file 2 "not a usable patch file: bad magic" - ${SACCADE} train-cnn ${CNN_CHECK} ${CNN_FX}/garbage.bin --eval-only --init ${CNN_SHIPPED})
  set_tests_properties(cli/train_cnn_bad_second_file PROPERTIES FIXTURES_REQUIRED cnn_fx)
endif()
if(EXISTS ${CNN_SHIPPED})
  saccade_cli_test(cnn_bench_shipped_weights 0 "cpu classifyPoints" - ${SACCADE} cnn-bench --weights ${CNN_SHIPPED} --samples 100 --reps 1 --backend cpu)
endif()
# AIM: learn-aim from the headless game and from image files, the saliency command on both backends
# with the shipped basis, bad inputs (exit 2, one line), and one quick benchmark run.
file(WRITE ${WORK}/not_a_basis.bin "this is text, not an AIM basis\n")
saccade_cli_test(learn_aim_missing_frames 2 "/nonexistent/frames: no such frame directory or image file"
  - ${SACCADE} learn-aim --frames /nonexistent/frames -o ${WORK}/never.bin)
saccade_cli_test(learn_aim_no_source 2 "give --frames" - ${SACCADE} learn-aim -o ${WORK}/never.bin)
saccade_cli_test(learn_aim_not_an_image 2 "not a readable image" - ${SACCADE} learn-aim --frames ${WORK}/not_an_image.png -o ${WORK}/never.bin)
saccade_cli_test(learn_aim_game 0 "FastICA \\(symmetric, tanh\\): converged" ${WORK}/learned_basis.bin
  ${SACCADE} learn-aim --game rooftop --frames-count 20 --patches 4000 --patch 5 --variance 0.95 -o ${WORK}/learned_basis.bin)
saccade_cli_test(learn_aim_files 0 "PCA: kept" ${WORK}/learned_files.bin
  ${SACCADE} learn-aim --frames ${WORK}/demo.png --patches 4000 --patch 5 -o ${WORK}/learned_files.bin)
saccade_cli_test(aim_cpu 0 "wrote" ${WORK}/aim_cpu.png ${SACCADE} aim ${WORK}/demo.png --backend cpu -o ${WORK}/aim_cpu.png)
saccade_cli_test(aim_vulkan 0 "wrote" ${WORK}/aim_vulkan.png ${SACCADE} aim ${WORK}/demo.png -o ${WORK}/aim_vulkan.png)
saccade_cli_test(aim_learned_basis 0 "K=[0-9]+ p=5" ${WORK}/aim_learned.png
  ${SACCADE} aim ${WORK}/demo.png --basis ${WORK}/learned_basis.bin --set aim.scaling=per_feature -o ${WORK}/aim_learned.png)
saccade_cli_test(aim_corrupt_basis 2 "not_a_basis.bin: not an AIM basis file" - ${SACCADE} aim ${WORK}/demo.png --basis ${WORK}/not_a_basis.bin -o ${WORK}/x.png)
saccade_cli_test(aim_missing_basis 2 "cannot open AIM basis file" - ${SACCADE} aim ${WORK}/demo.png --basis /nonexistent.bin -o ${WORK}/x.png)
saccade_cli_test(aim_patch_too_large 2 "smaller than the" - ${SACCADE} aim ${WORK}/demo.png --set aim.scale=0.1 --set vision.width=64 --set vision.height=64 -o ${WORK}/x.png)
saccade_cli_test(aim_bench 0 "vulkan/cpu" - ${SACCADE} aim-bench --scales 0.25 --repeat 1)
# Presets by name (assets/presets/NAME.toml): the eval preset runs the pipeline bench on both
# backends; an unknown name is one error line naming the file looked for.
saccade_cli_test(bench_cpu_eval_preset 0 "target: cpu backend >= 100 frames/s" ${WORK}/bench_cpu.json
  ${SACCADE} bench --game rooftop --frames 2 --backend cpu --preset eval --json ${WORK}/bench_cpu.json)
saccade_cli_test(bench_vulkan_eval_preset 0 "process CPU time" ${WORK}/bench_vulkan.json
  ${SACCADE} bench --game rooftop --frames 1 --backend vulkan --preset eval --json ${WORK}/bench_vulkan.json)
saccade_cli_test(bench_unknown_preset 2 "presets/nosuch[.]toml: cannot open preset file" -
  ${SACCADE} bench --frames 1 --backend cpu --preset nosuch)
set_tests_properties(cli/learn_aim_files cli/aim_cpu cli/aim_vulkan cli/aim_learned_basis cli/aim_corrupt_basis
  cli/aim_missing_basis cli/aim_patch_too_large PROPERTIES DEPENDS cli/demo FIXTURES_REQUIRED demo_png)
set_tests_properties(cli/learn_aim_game PROPERTIES FIXTURES_SETUP learned_basis)
set_tests_properties(cli/aim_learned_basis PROPERTIES DEPENDS cli/learn_aim_game FIXTURES_REQUIRED learned_basis)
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
saccade_cli_test(capture_bench 0 "floor +X round trip \\(XSync\\) median .*, xshm request 0" ${WORK}/bench.json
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

# dump-frames (a .srec of the built-in game with ground truth) and the top-level debugger options.
saccade_cli_test(dump_frames 0 "exported 3 frames" ${WORK}/dumped_png/frame_000002.png
  sh -c "${SACCADE} dump-frames --frames 3 -o ${WORK}/dumped.srec && ${SACCADE} export ${WORK}/dumped.srec --png ${WORK}/dumped_png")
saccade_cli_test(debugger_no_such_window 2 "no visible window titled .*zz-no-such-game"
  - ${XVFB} ${SACCADE} --window zz-no-such-game --screenshot ${WORK}/x.png --backend cpu)
saccade_cli_test(debugger_seek_needs_recording 2 "--seek requires --recording" - ${SACCADE} --seek 3)
saccade_cli_test(dump_frames_needs_out 2 "--out" - ${SACCADE} dump-frames --frames 3)
saccade_cli_test(debugger_bad_backend 2 "backend" - ${SACCADE} --backend nope)

# eval: results do not depend on --jobs or --shard, and eval-merge joins shards exactly
# (tests/cli/eval_shard_merge.sh); then eval-merge's refusals, on the files that test leaves.
set(SHARD_MERGE ${CMAKE_CURRENT_SOURCE_DIR}/eval_shard_merge.sh)
add_test(NAME cli/eval_shard_merge_random COMMAND ${SHARD_MERGE} ${SACCADE} ${WORK} random 7 3 50000)
# The vision agent: two games that must jump out of the launch hallway (~90 m) to reach the cap.
add_test(NAME cli/eval_shard_merge_rooftop COMMAND ${SHARD_MERGE} ${SACCADE} ${WORK} rooftop 2 2 100 --backend cpu)
set_tests_properties(cli/eval_shard_merge_random cli/eval_shard_merge_rooftop PROPERTIES LABELS cli)
# eval --vision off (no pipeline) plays the same rooftop games as the full pipeline.
add_test(NAME cli/eval_vision_off_same_games COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eval_vision_off.sh ${SACCADE} 1 100)
set_tests_properties(cli/eval_vision_off_same_games PROPERTIES LABELS cli)
set_tests_properties(cli/eval_shard_merge_random PROPERTIES FIXTURES_SETUP eval_shards)
set(SHARDS ${WORK}/shard_random)
file(WRITE ${WORK}/not_json.json "{ this is not json\n")
file(WRITE ${WORK}/not_eval.json "{\"device\": \"llvmpipe\"}\n")
file(WRITE ${WORK}/bad_hist.json "{\"game\":\"rooftop\",\"agent\":\"rooftop\",\"seed\":1,\"games_total\":1,\"cap_m\":100,\"per_game\":[],\"press_histogram_20ms\":[1,\"x\"]}\n")
file(WRITE ${WORK}/bad_cap.json "{\"game\":\"rooftop\",\"agent\":\"rooftop\",\"seed\":1,\"games_total\":1,\"cap_m\":\"big\",\"per_game\":[]}\n")
saccade_cli_test(eval_shard_bad_syntax 2 "--shard: expected K/N with 1 <= K <= N, got '4/3'" -
  ${SACCADE} eval --agent random --games 5 --shard 4/3)
saccade_cli_test(eval_shard_not_a_fraction 2 "--shard: expected K/N" - ${SACCADE} eval --agent random --games 5 --shard x)
saccade_cli_test(eval_shard_more_than_games 2 "3 shards for only 2 games" -
  ${SACCADE} eval --agent random --games 2 --shard 1/3)
saccade_cli_test(eval_merge_missing_file 2 "/nonexistent.json: cannot open eval JSON" -
  ${SACCADE} eval-merge /nonexistent.json)
saccade_cli_test(eval_merge_not_json 2 "not_json.json: not a JSON document" - ${SACCADE} eval-merge ${WORK}/not_json.json)
saccade_cli_test(eval_merge_bad_histogram 2 "bad_hist.json: press_histogram_20ms needs 20 integer bins" -
  ${SACCADE} eval-merge ${WORK}/bad_hist.json)
saccade_cli_test(eval_merge_malformed 2 "bad_cap.json: malformed eval result" - ${SACCADE} eval-merge ${WORK}/bad_cap.json)
saccade_cli_test(eval_merge_not_eval 2 "not_eval.json: not a saccade eval result" - ${SACCADE} eval-merge ${WORK}/not_eval.json)
saccade_cli_test(eval_merge_missing_seeds 2 "2 of 7 games missing \\(first: seed 5\\)" -
  ${SACCADE} eval-merge ${SHARDS}/s1.json ${SHARDS}/s3.json)
saccade_cli_test(eval_merge_partial 0 "games 5  mean" - ${SACCADE} eval-merge ${SHARDS}/s1.json ${SHARDS}/s3.json --allow-partial)
saccade_cli_test(eval_merge_duplicate_seed 2 "seed 3 appears in .*s1.json and .*s1.json" -
  ${SACCADE} eval-merge ${SHARDS}/s1.json ${SHARDS}/s1.json ${SHARDS}/s2.json ${SHARDS}/s3.json)
saccade_cli_test(eval_merge_other_evaluation 2 "are not the same evaluation: 'agent'" -
  ${SACCADE} eval-merge ${SHARDS}/ref.json ${WORK}/shard_rooftop/ref.json)
set_tests_properties(cli/eval_merge_missing_seeds cli/eval_merge_partial cli/eval_merge_duplicate_seed
  cli/eval_merge_other_evaluation PROPERTIES FIXTURES_REQUIRED eval_shards)
set_tests_properties(cli/eval_shard_merge_rooftop PROPERTIES FIXTURES_SETUP eval_shards_rooftop)
set_tests_properties(cli/eval_merge_other_evaluation PROPERTIES FIXTURES_REQUIRED "eval_shards;eval_shards_rooftop")
# live: autoplay of the real `saccade-game rooftop` window under a private Xvfb (label x11 and cli):
# keys reach the game, distances read from the screen match the game's log, nothing stays pressed
# after SIGTERM, the recording replays frame-exact and damaged copies read up to the damage; window
# closed mid-run; the X server killed mid-run; focus loss and the panic key; disk full while recording (root: tmpfs); one-line
# errors for bad targets.
set(GAME $<TARGET_FILE:saccade-game>)
set(KEYSTATE $<TARGET_FILE:saccade_test_keystate>)
add_test(NAME cli/live_rooftop COMMAND ${XVFB} ${CMAKE_CURRENT_SOURCE_DIR}/live_rooftop.sh ${SACCADE} ${GAME} ${KEYSTATE} ${WORK}/live_rooftop 40)
add_test(NAME cli/live_window_closed COMMAND ${XVFB} ${CMAKE_CURRENT_SOURCE_DIR}/live_window_closed.sh ${SACCADE} ${GAME} ${KEYSTATE} ${WORK}/live_closed)
add_test(NAME cli/live_disk_full COMMAND ${XVFB} ${CMAKE_CURRENT_SOURCE_DIR}/live_disk_full.sh ${SACCADE} ${GAME} ${KEYSTATE})
add_test(NAME cli/live_double_term COMMAND ${XVFB} ${CMAKE_CURRENT_SOURCE_DIR}/live_double_term.sh ${SACCADE} ${GAME} ${KEYSTATE} ${WORK}/live_double_term)
add_test(NAME cli/live_lost_server COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_lost_server.sh ${SACCADE} ${GAME})
add_test(NAME cli/live_focus_panic COMMAND ${XVFB} ${CMAKE_CURRENT_SOURCE_DIR}/live_focus_panic.sh ${SACCADE} ${GAME} ${TEST_WINDOW} ${KEYSTATE})
set_tests_properties(cli/live_rooftop cli/live_window_closed cli/live_double_term cli/live_disk_full cli/live_lost_server cli/live_focus_panic PROPERTIES
  LABELS "cli;x11" TIMEOUT 150)
set_tests_properties(cli/live_rooftop PROPERTIES TIMEOUT 220)  # 40 s of play + up to 90 s for the first game over
set_tests_properties(cli/live_disk_full PROPERTIES SKIP_RETURN_CODE 77)
saccade_cli_test(live_help 0 "--hash-log" - ${SACCADE} live --help)
saccade_cli_test(live_no_target 2 "say what to capture" - ${SACCADE} live --agent rooftop)
saccade_cli_test(live_unreachable_display 2 "cannot open X display ':987'" - env DISPLAY=:987 ${SACCADE} live --window game)
saccade_cli_test(live_unknown_window 2 "no visible window titled '\\*zz-no-such-game\\*'"
  - ${XVFB} ${SACCADE} live --window zz-no-such-game)
saccade_cli_test(live_unknown_agent 2 "libsaccade_agent_nosuch.so not found" - ${SACCADE} live --window game --agent nosuch)
saccade_cli_test(live_bad_hud_font 2 "cannot open HUD font file" - ${SACCADE} live --window game --hud-font /nonexistent/font.txt)
saccade_cli_test(export_hashes 0 "exported [0-9]+ frames" ${WORK}/closed.hashes ${SACCADE} export ${WORK}/closed.srec --hashes ${WORK}/closed.hashes)
set_tests_properties(cli/export_hashes PROPERTIES FIXTURES_REQUIRED closed_srec)

# The main job without a display (`./run` on a server): headless autoplay with per-game progress.
add_test(NAME cli/headless_autoplay_reports_progress COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/headless_autoplay.sh ${SACCADE})
set_tests_properties(cli/headless_autoplay_reports_progress PROPERTIES LABELS cli TIMEOUT 240)
