# shaders/: one .comp per kernel (<stage>_<step>.comp), common/*.glsl includes. Compiled to SPIR-V
# at build time and embedded in saccade_shaders; look kernels up with saccade::shaders::spirv(name).
saccade_add_shader_library(saccade_shaders ${CMAKE_CURRENT_SOURCE_DIR}
  frame_resize
  foveate_downsample
  foveate_blend
  edges_sobel
  cnn_patches
  cnn_forward
  cnn_pad
  cnn_conv1
  cnn_conv2
  cnn_classify
  dispatch_args
  hough_compact
  hough_vote
  hough_peaks
  salient_max
  salient_peaks

  aim_downscale
  aim_project
  aim_project_unrolled
  aim_minmax
  aim_histogram
  aim_hist_sum
  aim_info
  aim_blur
  aim_normalize
  aim_resample)
