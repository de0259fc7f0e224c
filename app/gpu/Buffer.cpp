// Implementation of Buffer (Buffer.h).
#include "gpu/Buffer.h"

#include "gpu/Context.h"
#include "gpu/VkCheck.h"

namespace saccade::gpu {

core::Result<Buffer> Buffer::create(const GpuContext& ctx, VkDeviceSize bytes, MemoryKind kind,
                                    VkBufferUsageFlags extraUsage) {
  Buffer b;
  b.m_device = ctx.device();
  b.m_size = bytes == 0 ? 4 : bytes;  // zero-sized buffers are invalid; keep a word
  b.m_maxTexels = ctx.info().limits.maxTexelBufferElements;
  VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bi.size = b.m_size;
  bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
             VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | extraUsage;
  bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  SACCADE_VK_TRY(vkCreateBuffer(b.m_device, &bi, nullptr, &b.m_buffer));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(b.m_device, b.m_buffer, &req);
  int type = -1;
  if (kind == MemoryKind::Host) {
    type = ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                      VK_MEMORY_PROPERTY_HOST_COHERENT_BIT |
                                                      VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    if (type < 0)
      type = ctx.findMemoryType(req.memoryTypeBits,
                                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  } else {
    type = ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  }
  if (type < 0) return core::makeError(core::ErrorCode::Runtime, "no suitable Vulkan memory type for a buffer");
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = static_cast<uint32_t>(type);
  SACCADE_VK_TRY(vkAllocateMemory(b.m_device, &ai, nullptr, &b.m_memory));
  SACCADE_VK_TRY(vkBindBufferMemory(b.m_device, b.m_buffer, b.m_memory, 0));
  if (kind == MemoryKind::Host) SACCADE_VK_TRY(vkMapMemory(b.m_device, b.m_memory, 0, VK_WHOLE_SIZE, 0, &b.m_mapped));
  return b;
}

core::Result<VkBufferView> Buffer::texelView(VkFormat format) const {
  for (const auto& [f, view] : m_views)
    if (f == format) return view;
  const VkDeviceSize texel = format == VK_FORMAT_R32G32B32A32_SFLOAT || format == VK_FORMAT_R32G32B32A32_UINT ? 16 : 4;
  if (m_size / texel > m_maxTexels)
    return core::makeError(core::ErrorCode::Runtime, "a buffer of " + std::to_string(m_size / texel) +
                                                         " texels exceeds the device's texel-buffer limit of " +
                                                         std::to_string(m_maxTexels));
  VkBufferViewCreateInfo vi{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  vi.buffer = m_buffer;
  vi.format = format;
  vi.offset = 0;
  vi.range = m_size / texel * texel;
  VkBufferView view = VK_NULL_HANDLE;
  SACCADE_VK_TRY(vkCreateBufferView(m_device, &vi, nullptr, &view));
  m_views.emplace_back(format, view);
  return view;
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    destroy();
    m_device = o.m_device;
    m_buffer = o.m_buffer;
    m_memory = o.m_memory;
    m_size = o.m_size;
    m_mapped = o.m_mapped;
    m_maxTexels = o.m_maxTexels;
    m_views = std::move(o.m_views);
    o.m_views.clear();
    o.m_buffer = VK_NULL_HANDLE;
    o.m_memory = VK_NULL_HANDLE;
    o.m_mapped = nullptr;
    o.m_size = 0;
  }
  return *this;
}

void Buffer::destroy() {
  if (!m_device) return;
  for (const auto& v : m_views) vkDestroyBufferView(m_device, v.second, nullptr);
  m_views.clear();
  if (m_mapped) vkUnmapMemory(m_device, m_memory);
  if (m_buffer) vkDestroyBuffer(m_device, m_buffer, nullptr);
  if (m_memory) vkFreeMemory(m_device, m_memory, nullptr);
  m_buffer = VK_NULL_HANDLE;
  m_memory = VK_NULL_HANDLE;
  m_mapped = nullptr;
}

}  // namespace saccade::gpu
