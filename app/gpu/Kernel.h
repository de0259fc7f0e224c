// Kernel: one compute pipeline built from SPIR-V embedded at build time (shaders/<name>.comp).
// Bindings are pushed per dispatch (VK_KHR_push_descriptor): set 0 holds `buffers` storage buffers
// at bindings 0..buffers-1, then `images` storage images. Push constants carry live-tunable values;
// specialization constants fix shapes (workgroup size, feature counts).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/Result.h"

namespace saccade::gpu {

class GpuContext;

// The most bindings a kernel has (Kernel::create rejects more; ComputeBatch binds them from fixed arrays).
constexpr uint32_t kMaxKernelBindings = 16;

struct SpecConstant {
  uint32_t id;
  uint32_t bits;  // an int, uint or float's bit pattern (see specFloat)
};
inline SpecConstant specUint(uint32_t id, uint32_t v) { return {id, v}; }
SpecConstant specFloat(uint32_t id, float v);

struct KernelDesc {
  std::string name;                // shader file stem: "sobel_edges"
  uint32_t buffers = 0;            // storage buffers at bindings 0..buffers-1
  uint32_t images = 0;             // storage images after them
  uint32_t pushBytes = 0;          // size of the push-constant block (multiple of 4, <= 128)
  std::vector<SpecConstant> spec;  // specialization constants
  uint32_t uniformMask = 0;        // bit i: buffer binding i is a uniform buffer (small read-only data:
                                   // weights; on lavapipe a load at a constant offset is one scalar load
                                   // and a broadcast outside control flow, a gather of the lanes after an
                                   // early return or in a loop; a storage-buffer load a loop over the lanes)
  // Buffer bindings read as uniform texel buffers (`samplerBuffer` / `usamplerBuffer` + texelFetch)
  // through a view of this format: on lavapipe a texel fetch is a vector gather for all lanes at
  // once, where a storage-buffer load is a loop over the lanes with a branch per lane and component.
  struct TexelBinding {
    uint32_t binding;
    VkFormat format;
  };
  std::vector<TexelBinding> texels;
  VkFormat texelFormat(uint32_t binding) const {  // VK_FORMAT_UNDEFINED: not a texel binding
    for (const TexelBinding& t : texels)
      if (t.binding == binding) return t.format;
    return VK_FORMAT_UNDEFINED;
  }
};

// The descriptor type of buffer binding `binding` of a kernel (storage, uniform or uniform texel).
VkDescriptorType bufferDescriptorType(const KernelDesc& desc, uint32_t binding);

class Kernel {
 public:
  static core::Result<Kernel> create(const GpuContext& ctx, const KernelDesc& desc);
  Kernel() = default;
  ~Kernel() { destroy(); }
  Kernel(Kernel&& o) noexcept { *this = std::move(o); }
  Kernel& operator=(Kernel&& o) noexcept;
  Kernel(const Kernel&) = delete;
  Kernel& operator=(const Kernel&) = delete;

  const KernelDesc& desc() const { return m_desc; }
  VkPipeline pipeline() const { return m_pipeline; }
  VkPipelineLayout layout() const { return m_layout; }
  bool valid() const { return m_pipeline != VK_NULL_HANDLE; }

 private:
  void destroy();
  VkDevice m_device = VK_NULL_HANDLE;
  KernelDesc m_desc;
  VkShaderModule m_module = VK_NULL_HANDLE;
  VkDescriptorSetLayout m_setLayout = VK_NULL_HANDLE;
  VkPipelineLayout m_layout = VK_NULL_HANDLE;
  VkPipeline m_pipeline = VK_NULL_HANDLE;
};

// Workgroups needed to cover n items with groups of `local`.
inline uint32_t groupsFor(uint32_t n, uint32_t local) { return (n + local - 1) / local; }

}  // namespace saccade::gpu
