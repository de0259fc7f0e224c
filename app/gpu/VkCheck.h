// VkResult checking: SACCADE_VK_TRY turns a failed Vulkan call into an Error naming the VkResult,
// the expression, file and line, and returns it from the enclosing Result-returning function.
#pragma once

#include <string>

#include <vulkan/vulkan.h>

#include "core/Result.h"

namespace saccade::gpu {

const char* vkResultName(VkResult r);

inline core::Error vkError(VkResult r, const char* expr, const char* file, int line) {
  std::string f(file);
  const auto slash = f.rfind('/');
  if (slash != std::string::npos) f = f.substr(slash + 1);
  return core::makeError(core::ErrorCode::Runtime, std::string("Vulkan call failed: ") + vkResultName(r) +
                                                       " from " + expr + " (" + f + ":" + std::to_string(line) + ")");
}

}  // namespace saccade::gpu

#define SACCADE_VK_TRY(expr)                                                         \
  do {                                                                               \
    const VkResult saccadeVkResult_ = (expr);                                        \
    if (saccadeVkResult_ != VK_SUCCESS)                                              \
      return ::saccade::gpu::vkError(saccadeVkResult_, #expr, __FILE__, __LINE__);   \
  } while (0)
