// Embedded SPIR-V of every kernel in shaders/*.comp, compiled at build time (cmake/Shaders.cmake).
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace saccade::shaders {

// The SPIR-V words of kernel `name` (file stem of its .comp); empty if there is no such kernel.
std::span<const uint32_t> spirv(std::string_view name);

}  // namespace saccade::shaders
