// Implementation of GpuContext (Context.h): instance, validation messenger, device selection.
#include "gpu/Context.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "core/Log.h"
#include "gpu/VkCheck.h"

namespace saccade::gpu {

struct GpuContext::MutexHolder {
  std::mutex mutex;
};

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

const char* typeName(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU (software)";
    default: return "other";
  }
}

int typeRank(VkPhysicalDeviceType t) {  // lower is preferred: a real GPU first, lavapipe last
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

bool hasLayer(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) { return !std::strcmp(l.layerName, name); });
}

bool hasInstanceExtension(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data());
  return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) { return !std::strcmp(e.extensionName, name); });
}

bool hasDeviceExtension(VkPhysicalDevice pd, const char* name) {
  uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
  return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) { return !std::strcmp(e.extensionName, name); });
}

// Describes a physical device; returns false in `usable` with a reason if it cannot run Saccade.
DeviceInfo describe(VkPhysicalDevice pd, bool& usable, std::string& whyNot) {
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES, &driver};
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &subgroup};
  vkGetPhysicalDeviceProperties2(pd, &props);
  DeviceInfo info;
  info.name = props.properties.deviceName;
  info.type = typeName(props.properties.deviceType);
  info.deviceType = props.properties.deviceType;
  info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
  info.apiVersion = props.properties.apiVersion;
  info.vendorId = props.properties.vendorID;
  info.deviceId = props.properties.deviceID;
  info.isSoftware = props.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ||
                    lower(info.name).find("llvmpipe") != std::string::npos;
  info.limits = props.properties.limits;
  info.subgroupSize = subgroup.subgroupSize;

  usable = true;
  if (VK_API_VERSION_MINOR(info.apiVersion) < 2 && VK_API_VERSION_MAJOR(info.apiVersion) == 1) {
    usable = false;
    whyNot = "needs Vulkan 1.2";
    return info;
  }
  // The kernels' reductions and compaction use subgroup operations (no shared memory or barriers).
  constexpr VkSubgroupFeatureFlags kSubgroupOps =
      VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT | VK_SUBGROUP_FEATURE_BALLOT_BIT;
  if (!(subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) || (subgroup.supportedOperations & kSubgroupOps) != kSubgroupOps) {
    usable = false;
    whyNot = "lacks subgroup basic, arithmetic and ballot operations in compute shaders";
    return info;
  }
  if (!hasDeviceExtension(pd, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME)) {
    usable = false;
    whyNot = "lacks VK_KHR_push_descriptor";
    return info;
  }
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
  for (uint32_t i = 0; i < n; ++i) {
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
      info.queueFamily = i;
      info.timestampValidBits = families[i].timestampValidBits;
      return info;
    }
  }
  usable = false;
  whyNot = "has no compute queue";
  return info;
}

struct InstanceOwner {  // destroys the instance on early error returns
  VkInstance instance = VK_NULL_HANDLE;
  ~InstanceOwner() { if (instance) vkDestroyInstance(instance, nullptr); }
};

core::Result<VkInstance> createInstance(const GpuOptions& options, bool& withMessenger) {
  if (options.validation && !hasLayer(kValidationLayer))
    return core::makeError(core::ErrorCode::NoDevice,
                           "Vulkan validation requested but VK_LAYER_KHRONOS_validation is not installed "
                           "(apt install vulkan-validationlayers)");
  withMessenger = options.validation && hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "saccade";
  app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
  app.pEngineName = "saccade";
  app.apiVersion = VK_API_VERSION_1_2;
  std::vector<const char*> layers, exts;
  if (options.validation) layers.push_back(kValidationLayer);
  if (withMessenger) exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  ci.enabledExtensionCount = static_cast<uint32_t>(exts.size());
  ci.ppEnabledExtensionNames = exts.data();
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&ci, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    return core::makeError(core::ErrorCode::NoDevice,
                           std::string("no usable Vulkan driver (") + vkResultName(r) +
                               "); install mesa-vulkan-drivers for lavapipe");
  if (r != VK_SUCCESS) return vkError(r, "vkCreateInstance", __FILE__, __LINE__);
  return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance, &n, nullptr);
  std::vector<VkPhysicalDevice> devices(n);
  vkEnumeratePhysicalDevices(instance, &n, devices.data());
  devices.resize(n);
  return devices;
}

}  // namespace

GpuOptions GpuOptions::fromEnvironment() {
  GpuOptions o;
  if (const char* v = std::getenv("SACCADE_VALIDATION")) o.validation = std::strcmp(v, "0") != 0 && *v;
  if (const char* d = std::getenv("SACCADE_DEVICE")) o.deviceFilter = d;
  return o;
}

core::Result<std::vector<DeviceInfo>> GpuContext::enumerate(const GpuOptions& options) {
  GpuOptions plain = options;
  plain.validation = false;
  bool messenger = false;
  auto inst = createInstance(plain, messenger);
  if (!inst) return inst.error();
  InstanceOwner owner{inst.value()};
  std::vector<DeviceInfo> out;
  for (VkPhysicalDevice pd : physicalDevices(owner.instance)) {
    bool usable = false;
    std::string why;
    out.push_back(describe(pd, usable, why));
  }
  return out;
}

core::Result<std::unique_ptr<GpuContext>> GpuContext::create(const GpuOptions& options) {
  std::unique_ptr<GpuContext> ctx(new GpuContext());
  ctx->m_messagesMutex = std::make_unique<MutexHolder>();
  bool withMessenger = false;
  auto inst = createInstance(options, withMessenger);
  if (!inst) return inst.error();
  ctx->m_instance = inst.value();
  ctx->m_validation = options.validation;

  if (withMessenger) {
    auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(ctx->m_instance, "vkCreateDebugUtilsMessengerEXT"));
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mi.pfnUserCallback = &GpuContext::onMessage;
    mi.pUserData = ctx.get();
    if (createMessenger) SACCADE_VK_TRY(createMessenger(ctx->m_instance, &mi, nullptr, &ctx->m_messenger));
  }

  // Choose the device.
  const auto devices = physicalDevices(ctx->m_instance);
  if (devices.empty())
    return core::makeError(core::ErrorCode::NoDevice,
                           "no Vulkan device found; install mesa-vulkan-drivers for lavapipe");
  const std::string filter = lower(options.deviceFilter);
  int best = -1, bestRank = 1 << 30;
  std::string seen, rejected;
  for (size_t i = 0; i < devices.size(); ++i) {
    bool usable = false;
    std::string why;
    DeviceInfo info = describe(devices[i], usable, why);
    seen += (seen.empty() ? "" : ", ") + info.name;
    const bool matches = filter.empty() || (filter == "lavapipe" ? info.isSoftware
                                                                 : lower(info.name).find(filter) != std::string::npos);
    if (!matches) continue;
    if (!usable) {
      rejected += (rejected.empty() ? "" : "; ") + info.name + " " + why;
      continue;
    }
    const int rank = typeRank(info.isSoftware ? VK_PHYSICAL_DEVICE_TYPE_CPU : info.deviceType);
    if (rank < bestRank) {
      bestRank = rank;
      best = static_cast<int>(i);
      ctx->m_info = std::move(info);
    }
  }
  if (best < 0) {
    if (!filter.empty() && rejected.empty())
      return core::makeError(core::ErrorCode::NoDevice,
                             "SACCADE_DEVICE='" + options.deviceFilter + "' matches no Vulkan device (found: " + seen + ")");
    return core::makeError(core::ErrorCode::NoDevice, "no usable Vulkan device: " + rejected);
  }
  ctx->m_physical = devices[static_cast<size_t>(best)];

  // Logical device with one compute queue and the features the kernels use.
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qi.queueFamilyIndex = ctx->m_info.queueFamily;
  qi.queueCount = 1;
  qi.pQueuePriorities = &priority;
  const char* deviceExts[] = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceFeatures2 supported{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
  vkGetPhysicalDeviceFeatures2(ctx->m_physical, &supported);
  VkPhysicalDeviceVulkan12Features want12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  want12.hostQueryReset = f12.hostQueryReset;
  VkPhysicalDeviceFeatures2 want{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &want12};
  VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &want};
  di.queueCreateInfoCount = 1;
  di.pQueueCreateInfos = &qi;
  di.enabledExtensionCount = 1;
  di.ppEnabledExtensionNames = deviceExts;
  SACCADE_VK_TRY(vkCreateDevice(ctx->m_physical, &di, nullptr, &ctx->m_device));
  vkGetDeviceQueue(ctx->m_device, ctx->m_info.queueFamily, 0, &ctx->m_queue);
  ctx->m_cmdPushDescriptorSet = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
      vkGetDeviceProcAddr(ctx->m_device, "vkCmdPushDescriptorSetKHR"));
  if (!ctx->m_cmdPushDescriptorSet)
    return core::makeError(core::ErrorCode::NoDevice, ctx->m_info.name + ": vkCmdPushDescriptorSetKHR missing");

  VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pi.queueFamilyIndex = ctx->m_info.queueFamily;
  SACCADE_VK_TRY(vkCreateCommandPool(ctx->m_device, &pi, nullptr, &ctx->m_commandPool));
  core::logDebug("GPU: ", ctx->m_info.name, " (", ctx->m_info.type, "), validation ",
                 options.validation ? "on" : "off");
  return ctx;
}

GpuContext::~GpuContext() {
  if (m_device) {
    vkDeviceWaitIdle(m_device);
    if (m_commandPool) vkDestroyCommandPool(m_device, m_commandPool, nullptr);
    vkDestroyDevice(m_device, nullptr);
  }
  if (m_messenger) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(m_instance, m_messenger, nullptr);
  }
  if (m_instance) vkDestroyInstance(m_instance, nullptr);
}

VKAPI_ATTR VkBool32 VKAPI_CALL GpuContext::onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* user) {
  auto* self = static_cast<GpuContext*>(user);
  const std::string text = data && data->pMessage ? data->pMessage : "(no message)";
  self->m_messageCount.fetch_add(1);
  {
    std::lock_guard lock(self->m_messagesMutex->mutex);
    if (self->m_messages.size() < 100) self->m_messages.push_back(text);
  }
  core::log(severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? core::LogLevel::Error : core::LogLevel::Warn,
            "vulkan validation: ", text);
  return VK_FALSE;
}

std::vector<std::string> GpuContext::validationMessages() const {
  std::lock_guard lock(m_messagesMutex->mutex);
  return m_messages;
}

int GpuContext::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required) const {
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(m_physical, &mp);
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
    if ((typeBits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & required) == required) return static_cast<int>(i);
  return -1;
}

}  // namespace saccade::gpu
