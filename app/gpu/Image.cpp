// Implementation of Image (Image.h).
#include "gpu/Image.h"

#include "gpu/Context.h"
#include "gpu/VkCheck.h"

namespace saccade::gpu {

core::Result<Image> Image::create(const GpuContext& ctx, uint32_t width, uint32_t height, VkFormat format) {
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), format, &fp);
  if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT))
    return core::makeError(core::ErrorCode::Runtime, "image format " + std::to_string(format) +
                                                         " cannot be a storage image on " + ctx.info().name);
  Image im;
  im.m_device = ctx.device();
  im.m_width = width;
  im.m_height = height;
  im.m_format = format;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = format;
  ci.extent = {width, height, 1};
  ci.mipLevels = 1;
  ci.arrayLayers = 1;
  ci.samples = VK_SAMPLE_COUNT_1_BIT;
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  SACCADE_VK_TRY(vkCreateImage(im.m_device, &ci, nullptr, &im.m_image));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(im.m_device, im.m_image, &req);
  const int type = ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (type < 0) return core::makeError(core::ErrorCode::Runtime, "no device-local memory for an image");
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = static_cast<uint32_t>(type);
  SACCADE_VK_TRY(vkAllocateMemory(im.m_device, &ai, nullptr, &im.m_memory));
  SACCADE_VK_TRY(vkBindImageMemory(im.m_device, im.m_image, im.m_memory, 0));
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = im.m_image;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  SACCADE_VK_TRY(vkCreateImageView(im.m_device, &vi, nullptr, &im.m_view));
  return im;
}

Image& Image::operator=(Image&& o) noexcept {
  if (this != &o) {
    destroy();
    m_device = o.m_device;
    m_image = o.m_image;
    m_memory = o.m_memory;
    m_view = o.m_view;
    m_width = o.m_width;
    m_height = o.m_height;
    m_format = o.m_format;
    o.m_image = VK_NULL_HANDLE;
    o.m_memory = VK_NULL_HANDLE;
    o.m_view = VK_NULL_HANDLE;
  }
  return *this;
}

void Image::destroy() {
  if (!m_device) return;
  if (m_view) vkDestroyImageView(m_device, m_view, nullptr);
  if (m_image) vkDestroyImage(m_device, m_image, nullptr);
  if (m_memory) vkFreeMemory(m_device, m_memory, nullptr);
  m_view = VK_NULL_HANDLE;
  m_image = VK_NULL_HANDLE;
  m_memory = VK_NULL_HANDLE;
}

}  // namespace saccade::gpu
