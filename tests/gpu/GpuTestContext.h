// Shared by the GPU test suite: one GpuContext with validation layers on (the device from
// SACCADE_DEVICE, lavapipe in CI). Each test checks that no validation message appeared.
#pragma once

#include <doctest/doctest.h>

#include <memory>
#include <vector>

#include "core/Frame.h"
#include "core/Rng.h"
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

inline core::Frame randomFrame(int w, int h, uint64_t seed) {
  core::Frame f;
  f.width = w;
  f.height = h;
  f.rgba.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
  core::Rng rng(seed);
  for (auto& b : f.rgba) b = static_cast<uint8_t>(rng.uniformInt(0, 255));
  return f;
}

inline core::Frame solidFrame(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  core::Frame f;
  f.width = w;
  f.height = h;
  for (int i = 0; i < w * h; ++i) f.rgba.insert(f.rgba.end(), {r, g, b, 255});
  return f;
}

}  // namespace saccade::test
