// Implementation of ComputeBatch and the transfer helpers (ComputeBatch.h).
#include "gpu/ComputeBatch.h"

#include <array>
#include <cassert>
#include <cstring>
#include <utility>

#include "gpu/Context.h"
#include "gpu/VkCheck.h"

namespace saccade::gpu {

core::Result<ComputeBatch> ComputeBatch::create(const GpuContext& ctx) {
  ComputeBatch b;
  b.m_ctx = &ctx;
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.commandPool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  SACCADE_VK_TRY(vkAllocateCommandBuffers(ctx.device(), &ai, &b.m_cmd));
  VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  SACCADE_VK_TRY(vkCreateFence(ctx.device(), &fi, nullptr, &b.m_fence));
  if (ctx.info().timestampValidBits > 0) {
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = kMaxMarks + 1;
    SACCADE_VK_TRY(vkCreateQueryPool(ctx.device(), &qi, nullptr, &b.m_queries));
  }
  return b;
}

ComputeBatch& ComputeBatch::operator=(ComputeBatch&& o) noexcept {
  if (this != &o) {
    destroy();
    m_ctx = o.m_ctx;
    m_cmd = o.m_cmd;
    m_fence = o.m_fence;
    m_queries = o.m_queries;
    m_marks = std::move(o.m_marks);
    m_times = std::move(o.m_times);
    m_kernelTimes = std::move(o.m_kernelTimes);
    m_kernelMarks = o.m_kernelMarks;
    m_totalMs = o.m_totalMs;
    m_recording = o.m_recording;
    m_error = std::move(o.m_error);
    o.m_ctx = nullptr;
    o.m_cmd = VK_NULL_HANDLE;
    o.m_fence = VK_NULL_HANDLE;
    o.m_queries = VK_NULL_HANDLE;
  }
  return *this;
}

void ComputeBatch::destroy() {
  if (!m_ctx) return;
  VkDevice dev = m_ctx->device();
  if (m_queries) vkDestroyQueryPool(dev, m_queries, nullptr);
  if (m_fence) vkDestroyFence(dev, m_fence, nullptr);
  if (m_cmd) vkFreeCommandBuffers(dev, m_ctx->commandPool(), 1, &m_cmd);
  m_ctx = nullptr;
}

core::Status ComputeBatch::begin() {
  assert(m_ctx && !m_recording && "ComputeBatch::begin on an invalid or recording batch");
  SACCADE_VK_TRY(vkResetCommandBuffer(m_cmd, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  SACCADE_VK_TRY(vkBeginCommandBuffer(m_cmd, &bi));
  m_recording = true;
  m_error = {};
  m_marks.clear();
  if (m_queries) {
    vkCmdResetQueryPool(m_cmd, m_queries, 0, kMaxMarks + 1);
    vkCmdWriteTimestamp(m_cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, m_queries, 0);
  }
  return {};
}

bool ComputeBatch::bind(const Kernel& kernel, std::initializer_list<Binding> bindings, const void* push,
                        uint32_t pushBytes) {
  assert(m_recording && "dispatch outside begin()/submitAndWait()");
  assert(bindings.size() == kernel.desc().buffers + kernel.desc().images && "binding count does not match the kernel");
  assert(pushBytes == kernel.desc().pushBytes && "push-constant size does not match the kernel");
  // Fixed arrays: a dispatch records no heap allocation of its own (dozens per frame).
  if (bindings.size() > kMaxKernelBindings) {  // Kernel::create allows no more; a mismatch asserts above
    if (m_error.ok()) m_error = core::makeError(core::ErrorCode::Runtime, "kernel '" + kernel.desc().name + "': too many bindings");
    return false;
  }
  std::array<VkDescriptorBufferInfo, kMaxKernelBindings> bufferInfos{};
  std::array<VkDescriptorImageInfo, kMaxKernelBindings> imageInfos{};
  std::array<VkBufferView, kMaxKernelBindings> texelViews{};
  std::array<VkWriteDescriptorSet, kMaxKernelBindings> writes{};
  uint32_t i = 0;
  for (const Binding& b : bindings) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = i;
    w.descriptorCount = 1;
    if (b.buffer) {
      w.descriptorType = bufferDescriptorType(kernel.desc(), i);
      if (w.descriptorType == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
        auto view = b.buffer->texelView(kernel.desc().texelFormat(i));
        if (!view) {
          if (m_error.ok()) m_error = view.error();
          return false;  // submitAndWait reports it
        }
        texelViews[i] = *view;
        w.pTexelBufferView = &texelViews[i];
      } else {
        bufferInfos[i] = {b.buffer->handle(), 0, VK_WHOLE_SIZE};
        w.pBufferInfo = &bufferInfos[i];
      }
    } else {
      imageInfos[i] = {VK_NULL_HANDLE, b.image->view(), VK_IMAGE_LAYOUT_GENERAL};
      w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
      w.pImageInfo = &imageInfos[i];
    }
    writes[i] = w;
    ++i;
  }
  vkCmdBindPipeline(m_cmd, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.pipeline());
  if (i > 0) m_ctx->cmdPushDescriptorSet()(m_cmd, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.layout(), 0, i, writes.data());
  if (pushBytes) vkCmdPushConstants(m_cmd, kernel.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes, push);
  return true;
}

void ComputeBatch::dispatch(const Kernel& kernel, std::initializer_list<Binding> bindings, const void* push,
                            uint32_t pushBytes, uint32_t groupsX, uint32_t groupsY, uint32_t groupsZ) {
  if (!bind(kernel, bindings, push, pushBytes)) return;
  vkCmdDispatch(m_cmd, groupsX, groupsY, groupsZ);
  if (m_kernelMarks) addMark(kernel.desc().name, true);
}

void ComputeBatch::dispatchIndirect(const Kernel& kernel, std::initializer_list<Binding> bindings, const void* push,
                                    uint32_t pushBytes, const Buffer& args) {
  if (!bind(kernel, bindings, push, pushBytes)) return;
  vkCmdDispatchIndirect(m_cmd, args.handle(), 0);
  if (m_kernelMarks) addMark(kernel.desc().name, true);
}

void ComputeBatch::barrier() {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                     VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  vkCmdPipelineBarrier(m_cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                           VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                       0, 1, &mb, 0, nullptr, 0, nullptr);
}

void ComputeBatch::fill(const Buffer& buffer, uint32_t value) {
  vkCmdFillBuffer(m_cmd, buffer.handle(), 0, VK_WHOLE_SIZE, value);
}

void ComputeBatch::copy(const Buffer& src, const Buffer& dst, VkDeviceSize bytes) {
  VkBufferCopy region{0, 0, bytes};
  vkCmdCopyBuffer(m_cmd, src.handle(), dst.handle(), 1, &region);
}

namespace {

// A full-image layout transition that also orders all compute and transfer work around it.
void transition(VkCommandBuffer cmd, const Image& image, VkImageLayout from, VkImageLayout to) {
  VkImageMemoryBarrier ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  ib.srcAccessMask = from == VK_IMAGE_LAYOUT_UNDEFINED ? VkAccessFlags{0} : VkAccessFlags{VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT};
  ib.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                     VK_ACCESS_TRANSFER_WRITE_BIT;
  ib.oldLayout = from;
  ib.newLayout = to;
  ib.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  ib.image = image.handle();
  ib.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  vkCmdPipelineBarrier(cmd, from == VK_IMAGE_LAYOUT_UNDEFINED ? VkPipelineStageFlags{VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT} : stages, stages,
                       0, 0, nullptr, 0, nullptr, 1, &ib);
}

VkBufferImageCopy wholeImage(const Image& image) {
  VkBufferImageCopy r{};
  r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  r.imageExtent = {image.width(), image.height(), 1};
  return r;
}

}  // namespace

void ComputeBatch::initImage(const Image& image) {
  transition(m_cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
}

// Copies run in the transfer-optimal layouts; the image is back in GENERAL afterwards.
void ComputeBatch::copyToImage(const Buffer& src, const Image& dst) {
  transition(m_cmd, dst, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  const VkBufferImageCopy r = wholeImage(dst);
  vkCmdCopyBufferToImage(m_cmd, src.handle(), dst.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &r);
  transition(m_cmd, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL);
}

void ComputeBatch::copyFromImage(const Image& src, const Buffer& dst) {
  transition(m_cmd, src, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  const VkBufferImageCopy r = wholeImage(src);
  vkCmdCopyImageToBuffer(m_cmd, src.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.handle(), 1, &r);
  transition(m_cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL);
}

void ComputeBatch::mark(std::string stageName) { addMark(std::move(stageName), false); }

void ComputeBatch::addMark(std::string name, bool kernel) {
  if (!m_queries || m_marks.size() >= kMaxMarks) return;
  m_marks.push_back({std::move(name), kernel});
  vkCmdWriteTimestamp(m_cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, m_queries, static_cast<uint32_t>(m_marks.size()));
}

core::Status ComputeBatch::submitAndWait() {
  assert(m_recording && "submitAndWait without begin()");
  m_recording = false;
  SACCADE_VK_TRY(vkEndCommandBuffer(m_cmd));
  if (!m_error.ok()) return std::exchange(m_error, core::Status{});
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &m_cmd;
  SACCADE_VK_TRY(vkResetFences(m_ctx->device(), 1, &m_fence));
  SACCADE_VK_TRY(vkQueueSubmit(m_ctx->queue(), 1, &si, m_fence));
  SACCADE_VK_TRY(vkWaitForFences(m_ctx->device(), 1, &m_fence, VK_TRUE, UINT64_MAX));
  m_times.clear();
  m_kernelTimes.clear();
  m_totalMs = 0;
  if (m_queries && !m_marks.empty()) {
    std::vector<uint64_t> ticks(m_marks.size() + 1);
    SACCADE_VK_TRY(vkGetQueryPoolResults(m_ctx->device(), m_queries, 0, static_cast<uint32_t>(ticks.size()),
                                         ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
                                         VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    const uint32_t bits = m_ctx->info().timestampValidBits;
    const uint64_t mask = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
    const double nsPerTick = static_cast<double>(m_ctx->info().limits.timestampPeriod);
    double sinceStage = 0;  // the kernel marks' time since the last stage mark
    for (size_t i = 0; i < m_marks.size(); ++i) {
      const double ms = static_cast<double>((ticks[i + 1] - ticks[i]) & mask) * nsPerTick * 1e-6;
      m_totalMs += ms;
      if (m_marks[i].kernel) {
        m_kernelTimes.push_back({m_marks[i].name, ms});
        sinceStage += ms;
      } else {
        m_times.push_back({m_marks[i].name, sinceStage + ms});
        sinceStage = 0;
      }
    }
  }
  return {};
}

core::Status submitOnce(const GpuContext& ctx, const std::function<void(ComputeBatch&)>& record) {
  auto batch = ComputeBatch::create(ctx);
  if (!batch) return batch.error();
  SACCADE_TRY(batch->begin());
  record(*batch);
  return batch->submitAndWait();
}

core::Status upload(const GpuContext& ctx, const Buffer& dst, std::span<const std::byte> bytes) {
  if (bytes.size() > dst.size()) return core::makeError(core::ErrorCode::Runtime, "upload larger than the buffer");
  if (dst.mapped()) {
    std::memcpy(dst.mapped(), bytes.data(), bytes.size());
    return {};
  }
  auto staging = Buffer::create(ctx, bytes.size(), MemoryKind::Host);
  if (!staging) return staging.error();
  std::memcpy(staging->mapped(), bytes.data(), bytes.size());
  return submitOnce(ctx, [&](ComputeBatch& b) { b.copy(*staging, dst, bytes.size()); });
}

core::Status download(const GpuContext& ctx, const Buffer& src, std::span<std::byte> bytes) {
  if (bytes.size() > src.size()) return core::makeError(core::ErrorCode::Runtime, "download larger than the buffer");
  if (src.mapped()) {
    std::memcpy(bytes.data(), src.mapped(), bytes.size());
    return {};
  }
  auto staging = Buffer::create(ctx, bytes.size(), MemoryKind::Host);
  if (!staging) return staging.error();
  SACCADE_TRY(submitOnce(ctx, [&](ComputeBatch& b) {
    b.copy(src, *staging, bytes.size());
    b.barrier();
  }));
  std::memcpy(bytes.data(), staging->mapped(), bytes.size());
  return {};
}

}  // namespace saccade::gpu
