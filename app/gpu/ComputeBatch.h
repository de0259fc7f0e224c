// ComputeBatch: records dispatches, barriers, copies and per-stage GPU timestamps into one command
// buffer, submits it and waits (batched submission); submitOnce() wraps the one-shot case.
// Reusable: begin() again after submitAndWait(). Owned by one thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/Result.h"
#include "gpu/Buffer.h"
#include "gpu/Image.h"
#include "gpu/Kernel.h"

namespace saccade::gpu {

class GpuContext;

// One descriptor for a dispatch: a storage (or, per KernelDesc::uniformMask / texels, uniform or
// uniform texel) buffer or a storage image (in GENERAL layout).
struct Binding {
  Binding(const Buffer& b) : buffer(&b) {}  // NOLINT: implicit for brace lists
  Binding(const Image& i) : image(&i) {}    // NOLINT
  const Buffer* buffer = nullptr;
  const Image* image = nullptr;
};

struct StageTime {
  std::string name;
  double ms = 0.0;  // GPU time from the previous mark (or the batch start) to this one
};

class ComputeBatch {
 public:
  static constexpr uint32_t kMaxMarks = 256;  // stage and kernel marks of one batch
  static core::Result<ComputeBatch> create(const GpuContext& ctx);
  ComputeBatch() = default;
  ~ComputeBatch() { destroy(); }
  ComputeBatch(ComputeBatch&& o) noexcept { *this = std::move(o); }
  ComputeBatch& operator=(ComputeBatch&& o) noexcept;
  ComputeBatch(const ComputeBatch&) = delete;
  ComputeBatch& operator=(const ComputeBatch&) = delete;

  core::Status begin();
  void dispatch(const Kernel& kernel, std::initializer_list<Binding> bindings, const void* push,
                uint32_t pushBytes, uint32_t groupsX, uint32_t groupsY = 1, uint32_t groupsZ = 1);
  template <class Push>
  void dispatch(const Kernel& kernel, std::initializer_list<Binding> bindings, const Push& push,
                uint32_t groupsX, uint32_t groupsY = 1, uint32_t groupsZ = 1) {
    dispatch(kernel, bindings, &push, static_cast<uint32_t>(sizeof(Push)), groupsX, groupsY, groupsZ);
  }
  // A dispatch whose workgroup counts a kernel wrote into `args` (VkDispatchIndirectCommand at
  // offset 0; the buffer made with VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT), after a barrier().
  void dispatchIndirect(const Kernel& kernel, std::initializer_list<Binding> bindings, const void* push,
                        uint32_t pushBytes, const Buffer& args);
  template <class Push>
  void dispatchIndirect(const Kernel& kernel, std::initializer_list<Binding> bindings, const Push& push,
                        const Buffer& args) {
    dispatchIndirect(kernel, bindings, &push, static_cast<uint32_t>(sizeof(Push)), args);
  }
  // Makes all earlier compute/transfer writes visible to later compute/transfer/host access and to
  // indirect dispatches.
  void barrier();
  void fill(const Buffer& buffer, uint32_t value);
  void copy(const Buffer& src, const Buffer& dst, VkDeviceSize bytes);
  // Moves a fresh image to GENERAL (contents undefined) so kernels and copies can use it.
  void initImage(const Image& image);
  void copyToImage(const Buffer& src, const Image& dst);
  void copyFromImage(const Image& src, const Buffer& dst);
  // Marks the end of a stage: its GPU time runs from the previous stage mark (kernel marks between
  // them included).
  void mark(std::string stageName);
  // Profiling: also time every dispatch from then on (a timestamp after each), for kernelTimes().
  // Stage times keep their meaning. Off by default; stays set across begin().
  void setKernelMarks(bool on) { m_kernelMarks = on; }

  core::Status submitAndWait();
  // Per-stage GPU times of the last submitted batch (empty if timestamps are unsupported).
  const std::vector<StageTime>& stageTimes() const { return m_times; }
  // With setKernelMarks: one entry per dispatch of the last batch, named after its kernel, in order.
  const std::vector<StageTime>& kernelTimes() const { return m_kernelTimes; }
  double totalMs() const { return m_totalMs; }  // from begin() to the last mark

 private:
  void destroy();
  const GpuContext* m_ctx = nullptr;
  VkCommandBuffer m_cmd = VK_NULL_HANDLE;
  VkFence m_fence = VK_NULL_HANDLE;
  VkQueryPool m_queries = VK_NULL_HANDLE;
  struct Mark {
    std::string name;
    bool kernel = false;  // a kernel mark (setKernelMarks), else a stage mark
  };
  void addMark(std::string name, bool kernel);
  // Writes the descriptors and push constants of a dispatch; false (and m_error set) on failure.
  bool bind(const Kernel& kernel, std::initializer_list<Binding> bindings, const void* push, uint32_t pushBytes);
  std::vector<Mark> m_marks;
  std::vector<StageTime> m_times, m_kernelTimes;
  double m_totalMs = 0;
  bool m_recording = false, m_kernelMarks = false;
  core::Status m_error;  // the first error of a dispatch (a texel view not made), for submitAndWait
};

// Records `record` into a fresh batch, submits it and waits.
core::Status submitOnce(const GpuContext& ctx, const std::function<void(ComputeBatch&)>& record);

// Host <-> buffer transfers that work for both memory kinds (staging through a Host buffer when the
// target is not mapped).
core::Status upload(const GpuContext& ctx, const Buffer& dst, std::span<const std::byte> bytes);
core::Status download(const GpuContext& ctx, const Buffer& src, std::span<std::byte> bytes);
template <class T>
core::Status uploadSpan(const GpuContext& ctx, const Buffer& dst, std::span<const T> data) {
  return upload(ctx, dst, std::as_bytes(data));
}
template <class T>
core::Status downloadSpan(const GpuContext& ctx, const Buffer& src, std::span<T> data) {
  return download(ctx, src, std::as_writable_bytes(data));
}

}  // namespace saccade::gpu
