// Buffer: a move-only VkBuffer + VkDeviceMemory owner for storage data. Device buffers live in
// device-local memory; Host buffers are host-visible, coherent and persistently mapped (uploads,
// readbacks, and everything on lavapipe, where all memory is host memory).
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/Result.h"

namespace saccade::gpu {

class GpuContext;

enum class MemoryKind { Device, Host };

class Buffer {
 public:
  static core::Result<Buffer> create(const GpuContext& ctx, VkDeviceSize bytes, MemoryKind kind,
                                     VkBufferUsageFlags extraUsage = 0);
  Buffer() = default;
  ~Buffer() { destroy(); }
  Buffer(Buffer&& o) noexcept { *this = std::move(o); }
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return m_buffer; }
  VkDeviceSize size() const { return m_size; }
  bool valid() const { return m_buffer != VK_NULL_HANDLE; }
  // Mapped pointer; null for Device buffers in device-only memory.
  void* mapped() const { return m_mapped; }
  template <class T> std::span<T> as() const {
    return {static_cast<T*>(m_mapped), m_mapped ? static_cast<size_t>(m_size / sizeof(T)) : 0};
  }
  // A view of the whole buffer as texels of `format` (a 4- or 16-byte format), for kernels that
  // read it as a uniform texel buffer (KernelDesc::texels): made on first use, kept with the buffer.
  core::Result<VkBufferView> texelView(VkFormat format) const;

 private:
  void destroy();
  VkDevice m_device = VK_NULL_HANDLE;
  VkBuffer m_buffer = VK_NULL_HANDLE;
  VkDeviceMemory m_memory = VK_NULL_HANDLE;
  VkDeviceSize m_size = 0;
  void* m_mapped = nullptr;
  uint32_t m_maxTexels = 0;  // the device's maxTexelBufferElements
  mutable std::vector<std::pair<VkFormat, VkBufferView>> m_views;
};

}  // namespace saccade::gpu
