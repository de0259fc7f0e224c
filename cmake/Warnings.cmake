# saccade_warnings: the INTERFACE target every project target links for its warning flags.
add_library(saccade_warnings INTERFACE)
target_compile_options(saccade_warnings INTERFACE
  -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow -Wnon-virtual-dtor -Wpedantic
  # Vulkan structs are initialised as {VK_STRUCTURE_TYPE_...}: the rest is zero by the language.
  -Wno-missing-field-initializers
  $<$<BOOL:${SACCADE_WERROR}>:-Werror>)
