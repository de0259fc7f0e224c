// `saccade gpu-info`: the Vulkan device Saccade would use, its driver and API version, and the
// limits the pipeline relies on; --all lists every device; --json FILE for machines.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "gpu/Context.h"
#include "host/Command.h"

namespace saccade::host {

namespace {

std::string apiText(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

nlohmann::json describe(const gpu::DeviceInfo& d) {
  const auto& L = d.limits;
  return {{"name", d.name},
          {"type", d.type},
          {"driver", d.driver},
          {"api_version", apiText(d.apiVersion)},
          {"software", d.isSoftware},
          {"subgroup_size", d.subgroupSize},
          {"max_workgroup_invocations", L.maxComputeWorkGroupInvocations},
          {"max_workgroup_size", {L.maxComputeWorkGroupSize[0], L.maxComputeWorkGroupSize[1], L.maxComputeWorkGroupSize[2]}},
          {"max_shared_memory_bytes", L.maxComputeSharedMemorySize},
          {"max_push_constants_bytes", L.maxPushConstantsSize},
          {"max_storage_buffer_range", L.maxStorageBufferRange},
          {"timestamp_period_ns", L.timestampPeriod},
          {"timestamp_valid_bits", d.timestampValidBits}};
}

}  // namespace

void addGpuInfoCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("gpu-info", "Show the Vulkan device Saccade uses and the limits it relies on");
  struct Opts { bool all = false; std::string json; };
  auto opts = std::make_shared<Opts>();
  cmd->add_flag("--all", opts->all, "List every Vulkan device, not only the chosen one");
  cmd->add_option("--json", opts->json, "Also write the result as JSON to FILE");
  out.push_back({cmd, [opts]() -> int {
    const auto options = gpu::GpuOptions::fromEnvironment();
    auto ctx = gpu::GpuContext::create(options);
    if (!ctx) return reportError(ctx.error());
    const auto& d = ctx.value()->info();
    const auto& L = d.limits;
    std::printf("device:            %s (%s)\n", d.name.c_str(), d.type.c_str());
    std::printf("driver:            %s\n", d.driver.c_str());
    std::printf("vulkan api:        %s\n", apiText(d.apiVersion).c_str());
    std::printf("subgroup size:     %u\n", d.subgroupSize);
    std::printf("workgroup:         %u invocations max, size %u x %u x %u\n", L.maxComputeWorkGroupInvocations,
                L.maxComputeWorkGroupSize[0], L.maxComputeWorkGroupSize[1], L.maxComputeWorkGroupSize[2]);
    std::printf("shared memory:     %u bytes\n", L.maxComputeSharedMemorySize);
    std::printf("push constants:    %u bytes\n", L.maxPushConstantsSize);
    std::printf("storage buffer:    %u bytes max range\n", L.maxStorageBufferRange);
    std::printf("timestamps:        %u valid bits, %.3f ns per tick\n", d.timestampValidBits,
                static_cast<double>(L.timestampPeriod));
    std::printf("validation:        %s\n", ctx.value()->validationEnabled() ? "on" : "off");
    nlohmann::json j = describe(d);
    if (opts->all) {
      auto all = gpu::GpuContext::enumerate(options);
      if (!all) return reportError(all.error());
      nlohmann::json list = nlohmann::json::array();
      std::printf("all devices:\n");
      for (const auto& dev : all.value()) {
        std::printf("  %s (%s), Vulkan %s\n", dev.name.c_str(), dev.type.c_str(), apiText(dev.apiVersion).c_str());
        list.push_back(describe(dev));
      }
      j["all"] = list;
    }
    if (!opts->json.empty()) {
      auto st = writeJsonFile(opts->json, j.dump(2));
      if (!st) return reportError(st.error());
    }
    return 0;
  }});
}

}  // namespace saccade::host
