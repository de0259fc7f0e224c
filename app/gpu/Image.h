// Image: a move-only owner of a 2D storage image (VkImage + memory + view), kept in
// VK_IMAGE_LAYOUT_GENERAL once initialised by ComputeBatch::initImage (storage read/write, copies).
#pragma once

#include <cstdint>

#include <vulkan/vulkan.h>

#include "core/Result.h"

namespace saccade::gpu {

class GpuContext;

class Image {
 public:
  // format: a storage-capable format such as VK_FORMAT_R32_SFLOAT or VK_FORMAT_R8G8B8A8_UNORM.
  static core::Result<Image> create(const GpuContext& ctx, uint32_t width, uint32_t height, VkFormat format);
  Image() = default;
  ~Image() { destroy(); }
  Image(Image&& o) noexcept { *this = std::move(o); }
  Image& operator=(Image&& o) noexcept;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return m_image; }
  VkImageView view() const { return m_view; }
  uint32_t width() const { return m_width; }
  uint32_t height() const { return m_height; }
  VkFormat format() const { return m_format; }

 private:
  void destroy();
  VkDevice m_device = VK_NULL_HANDLE;
  VkImage m_image = VK_NULL_HANDLE;
  VkDeviceMemory m_memory = VK_NULL_HANDLE;
  VkImageView m_view = VK_NULL_HANDLE;
  uint32_t m_width = 0, m_height = 0;
  VkFormat m_format = VK_FORMAT_UNDEFINED;
};

}  // namespace saccade::gpu
