# app/gpu: Vulkan RAII owners, device selection, kernels, batched submission, timestamps.
add_library(saccade_gpu STATIC VkCheck.cpp Context.cpp Buffer.cpp Image.cpp Kernel.cpp ComputeBatch.cpp)
target_link_libraries(saccade_gpu PUBLIC saccade_core saccade_shaders Vulkan::Vulkan PRIVATE saccade_warnings)
