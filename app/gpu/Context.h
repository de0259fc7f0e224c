// GpuContext: the Vulkan instance, the chosen compute device and its queue. Device selection puts a
// real GPU first and falls back to lavapipe; SACCADE_DEVICE=lavapipe or =<name substring> overrides.
// Validation layers (SACCADE_VALIDATION=1, on in tests) report through a messenger that counts
// messages. Owned by one thread; every object created from it must be destroyed before it.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/Result.h"

namespace saccade::gpu {

struct GpuOptions {
  bool validation = false;   // enable VK_LAYER_KHRONOS_validation (error if the layer is missing)
  std::string deviceFilter;  // "" = best device; "lavapipe"; or a case-insensitive name substring
  // Defaults from the environment: SACCADE_VALIDATION=1, SACCADE_DEVICE=...
  static GpuOptions fromEnvironment();
};

struct DeviceInfo {
  std::string name;
  std::string type;           // "discrete GPU", "integrated GPU", "CPU (software)", ...
  VkPhysicalDeviceType deviceType = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  std::string driver;         // driver name and info string
  uint32_t apiVersion = 0;
  uint32_t vendorId = 0, deviceId = 0;
  bool isSoftware = false;    // lavapipe / llvmpipe
  VkPhysicalDeviceLimits limits{};
  uint32_t subgroupSize = 0;
  uint32_t queueFamily = 0;
  uint32_t timestampValidBits = 0;
};

class GpuContext {
 public:
  static core::Result<std::unique_ptr<GpuContext>> create(const GpuOptions& options);
  ~GpuContext();
  GpuContext(const GpuContext&) = delete;
  GpuContext& operator=(const GpuContext&) = delete;

  VkInstance instance() const { return m_instance; }
  VkPhysicalDevice physicalDevice() const { return m_physical; }
  VkDevice device() const { return m_device; }
  VkQueue queue() const { return m_queue; }
  VkCommandPool commandPool() const { return m_commandPool; }
  const DeviceInfo& info() const { return m_info; }
  bool validationEnabled() const { return m_validation; }
  PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet() const { return m_cmdPushDescriptorSet; }

  // Validation messages (warnings and errors) seen since creation; each is also logged.
  uint64_t validationMessageCount() const { return m_messageCount.load(); }
  std::vector<std::string> validationMessages() const;

  // Index of a memory type with all of `required` flags among `typeBits`, or -1.
  int findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required) const;

  // Lists every physical device as "name (type)" — for error messages and gpu-info.
  static core::Result<std::vector<DeviceInfo>> enumerate(const GpuOptions& options);

 private:
  GpuContext() = default;
  static VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                  VkDebugUtilsMessageTypeFlagsEXT types,
                                                  const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                  void* user);

  VkInstance m_instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
  VkPhysicalDevice m_physical = VK_NULL_HANDLE;
  VkDevice m_device = VK_NULL_HANDLE;
  VkQueue m_queue = VK_NULL_HANDLE;
  VkCommandPool m_commandPool = VK_NULL_HANDLE;
  PFN_vkCmdPushDescriptorSetKHR m_cmdPushDescriptorSet = nullptr;
  DeviceInfo m_info;
  bool m_validation = false;
  std::atomic<uint64_t> m_messageCount{0};
  mutable std::vector<std::string> m_messages;  // guarded by m_messagesMutex (callbacks may come from any thread)
  struct MutexHolder;
  std::unique_ptr<MutexHolder> m_messagesMutex;
};

}  // namespace saccade::gpu
