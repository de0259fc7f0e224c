// Tests of app/gpu on the real Vulkan device (lavapipe in CI) with validation layers on: device
// selection, buffer and image transfers, kernels from embedded SPIR-V, timestamps.
#include <doctest/doctest.h>

#include <cstdlib>
#include <numeric>

#include "gpu/ComputeBatch.h"
#include "gpu/Image.h"
#include "gpu/Kernel.h"
#include "GpuTestContext.h"

using namespace saccade;
using saccade::test::gpuContext;
using saccade::test::ValidationGuard;

TEST_SUITE("gpu") {

TEST_CASE("the context reports a device with the features the pipeline relies on") {
  ValidationGuard guard;
  const auto& info = gpuContext().info();
  MESSAGE("device: " << info.name << " (" << info.type << "), " << info.driver);
  CHECK(!info.name.empty());
  CHECK(info.limits.maxPushConstantsSize >= 128);
  CHECK(info.limits.maxComputeWorkGroupInvocations >= 256);
  CHECK(gpuContext().validationEnabled());
}

TEST_CASE("a device filter that matches nothing is a NoDevice error naming the filter") {
  gpu::GpuOptions o;
  o.deviceFilter = "no-such-gpu-xyz";
  auto r = gpu::GpuContext::create(o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == core::ErrorCode::NoDevice);
  CHECK(core::exitCode(r.error()) == 2);
  CHECK(r.error().message.find("SACCADE_DEVICE='no-such-gpu-xyz' matches no Vulkan device") != std::string::npos);
}

TEST_CASE("SACCADE_DEVICE=lavapipe selects the software device when it is installed") {
  gpu::GpuOptions o;
  o.deviceFilter = "lavapipe";
  auto r = gpu::GpuContext::create(o);
  REQUIRE(r.ok());
  CHECK(r.value()->info().isSoftware);
}

TEST_CASE("buffers round-trip through both memory kinds") {
  ValidationGuard guard;
  std::vector<uint32_t> data(4097);
  std::iota(data.begin(), data.end(), 7u);
  for (auto kind : {gpu::MemoryKind::Host, gpu::MemoryKind::Device}) {
    auto b = gpu::Buffer::create(gpuContext(), data.size() * 4, kind);
    REQUIRE(b.ok());
    REQUIRE(gpu::uploadSpan(gpuContext(), *b, std::span<const uint32_t>(data)).ok());
    std::vector<uint32_t> back(data.size());
    REQUIRE(gpu::downloadSpan(gpuContext(), *b, std::span<uint32_t>(back)).ok());
    CHECK(back == data);
  }
  auto small = gpu::Buffer::create(gpuContext(), 16, gpu::MemoryKind::Host);
  REQUIRE(small.ok());
  CHECK_FALSE(gpu::uploadSpan(gpuContext(), *small, std::span<const uint32_t>(data)).ok());
}

TEST_CASE("fill, copy and storage images in one batch, with stage timestamps") {
  ValidationGuard guard;
  auto& ctx = gpuContext();
  const uint32_t w = 33, h = 17;
  auto a = gpu::Buffer::create(ctx, w * h * 4, gpu::MemoryKind::Device);
  auto b = gpu::Buffer::create(ctx, w * h * 4, gpu::MemoryKind::Host);
  auto img = gpu::Image::create(ctx, w, h, VK_FORMAT_R32_SFLOAT);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(img.ok());
  auto batch = gpu::ComputeBatch::create(ctx);
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  batch->initImage(*img);
  batch->fill(*a, 0x3f800000u);  // 1.0f
  batch->barrier();
  batch->mark("fill");
  batch->copyToImage(*a, *img);
  batch->barrier();
  batch->copyFromImage(*img, *b);
  batch->barrier();
  batch->mark("image");
  REQUIRE(batch->submitAndWait().ok());
  for (float v : b->as<float>()) REQUIRE(v == 1.0f);
  REQUIRE(batch->stageTimes().size() == 2);
  CHECK(batch->stageTimes()[0].name == "fill");
  CHECK(batch->stageTimes()[1].name == "image");
  for (const auto& s : batch->stageTimes()) CHECK(s.ms >= 0.0);
}

TEST_CASE("kernels are built from embedded SPIR-V, unknown names and bad push sizes are errors") {
  ValidationGuard guard;
  const gpu::KernelDesc downsample{"foveate_downsample", 2, 0, 24, {}, 0, {{0, VK_FORMAT_R32G32B32A32_SFLOAT}}};
  auto ok = gpu::Kernel::create(gpuContext(), downsample);
  CHECK(ok.ok());
  auto missing = gpu::Kernel::create(gpuContext(), {"no_such_kernel", 1, 0, 0, {}});
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == "no embedded kernel named 'no_such_kernel'");
  gpu::KernelDesc badPushDesc = downsample;
  badPushDesc.pushBytes = 26;
  auto badPush = gpu::Kernel::create(gpuContext(), badPushDesc);
  CHECK_FALSE(badPush.ok());
}

TEST_CASE("a kernel's binding count must be the shader's (one error, no pipeline with a short layout)") {
  ValidationGuard guard;
  gpu::KernelDesc desc{"foveate_downsample", 1, 0, 24, {}, 0, {{0, VK_FORMAT_R32G32B32A32_SFLOAT}}};  // the shader has 2
  auto fewer = gpu::Kernel::create(gpuContext(), desc);
  REQUIRE_FALSE(fewer.ok());
  CHECK(fewer.error().message == "kernel 'foveate_downsample': 1 bindings given, the shader declares bindings 0..1");
  desc.buffers = 3;
  auto more = gpu::Kernel::create(gpuContext(), desc);
  REQUIRE_FALSE(more.ok());
  CHECK(more.error().message == "kernel 'foveate_downsample': 3 bindings given, the shader declares bindings 0..1");
}

TEST_CASE("texel views are made once per format; a texel binding must be a storage-buffer binding") {
  ValidationGuard guard;
  auto buffer = gpu::Buffer::create(gpuContext(), 64, gpu::MemoryKind::Host);
  REQUIRE(buffer.ok());
  auto floats = buffer->texelView(VK_FORMAT_R32_SFLOAT);
  auto again = buffer->texelView(VK_FORMAT_R32_SFLOAT);
  auto vec4s = buffer->texelView(VK_FORMAT_R32G32B32A32_SFLOAT);
  REQUIRE((floats.ok() && again.ok() && vec4s.ok()));
  CHECK(*floats == *again);
  CHECK(*floats != *vec4s);
  gpu::KernelDesc desc{"foveate_downsample", 2, 0, 24, {}};
  desc.texels = {{2, VK_FORMAT_R32_SFLOAT}};  // past the buffer bindings
  auto beyond = gpu::Kernel::create(gpuContext(), desc);
  REQUIRE_FALSE(beyond.ok());
  CHECK(beyond.error().message == "kernel 'foveate_downsample': bad texel-buffer binding");
  desc.texels = {{0, VK_FORMAT_R32_SFLOAT}};
  desc.uniformMask = 1;  // also a uniform buffer
  CHECK_FALSE(gpu::Kernel::create(gpuContext(), desc).ok());
}

}  // TEST_SUITE
