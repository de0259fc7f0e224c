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
set_tests_properties(cli/learn_aim_files cli/aim_cpu cli/aim_vulkan cli/aim_learned_basis cli/aim_corrupt_basis
  cli/aim_missing_basis cli/aim_patch_too_large PROPERTIES DEPENDS cli/demo FIXTURES_REQUIRED demo_png)
set_tests_properties(cli/learn_aim_game PROPERTIES FIXTURES_SETUP learned_basis)
set_tests_properties(cli/aim_learned_basis PROPERTIES DEPENDS cli/learn_aim_game FIXTURES_REQUIRED learned_basis)
