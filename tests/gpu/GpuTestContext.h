// Shared by the GPU test suite: one GpuContext with validation layers on (the device from
// SACCADE_DEVICE, lavapipe in CI). Each test checks that no validation message appeared.
#pragma once

#include <doctest/doctest.h>

#include <memory>
#include <vector>

#include "TestFrames.h"
#include "gpu/Context.h"

namespace saccade::test {

inline gpu::GpuContext& gpuContext() {
  static std::unique_ptr<gpu::GpuContext> ctx = [] {
    gpu::GpuOptions o = gpu::GpuOptions::fromEnvironment();
    o.validation = true;
    auto r = gpu::GpuContext::create(o);
    if (!r) FAIL("cannot create the Vulkan context: " << r.error().message);
    return std::move(r.value());
  }();
  return *ctx;
}

// Fails the current test if validation reported anything since `before`.
struct ValidationGuard {
  uint64_t before = gpuContext().validationMessageCount();
  ~ValidationGuard() {
    const uint64_t now = gpuContext().validationMessageCount();
    if (now != before) {
      for (const auto& m : gpuContext().validationMessages()) MESSAGE("validation: " << m);
      FAIL_CHECK("validation layers reported " << (now - before) << " message(s)");
    }
  }
};

}  // namespace saccade::test
