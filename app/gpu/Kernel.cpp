// Implementation of Kernel (Kernel.h).
#include "gpu/Kernel.h"

#include <algorithm>
#include <cstring>
#include <span>
#include <string>

#include "gpu/Context.h"
#include "gpu/VkCheck.h"
#include "shaders/Shaders.h"

namespace saccade::gpu {

namespace {

// The descriptor bindings a SPIR-V module declares (OpDecorate Binding / DescriptorSet), sorted and
// unique; `otherSet` is set when a variable lies in a descriptor set other than 0 (Kernel pushes set 0
// only). An empty result with `malformed` set: the words are not a SPIR-V module.
struct SpirvBindings {
  std::vector<uint32_t> bindings;
  bool otherSet = false, malformed = false;
};
SpirvBindings spirvBindings(std::span<const uint32_t> words) {
  constexpr uint32_t kMagic = 0x07230203u, kOpDecorate = 71, kBinding = 33, kDescriptorSet = 34;
  SpirvBindings r;
  if (words.size() < 5 || words[0] != kMagic) {
    r.malformed = true;
    return r;
  }
  for (size_t i = 5; i < words.size();) {
    const uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
    if (count == 0 || i + count > words.size()) {
      r.malformed = true;
      return r;
    }
    if (op == kOpDecorate && count >= 4) {
      if (words[i + 2] == kBinding) r.bindings.push_back(words[i + 3]);
      if (words[i + 2] == kDescriptorSet && words[i + 3] != 0) r.otherSet = true;
    }
    i += count;
  }
  std::sort(r.bindings.begin(), r.bindings.end());
  r.bindings.erase(std::unique(r.bindings.begin(), r.bindings.end()), r.bindings.end());
  return r;
}

}  // namespace

SpecConstant specFloat(uint32_t id, float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return {id, bits};
}

VkDescriptorType bufferDescriptorType(const KernelDesc& desc, uint32_t binding) {
  if ((desc.uniformMask >> binding) & 1u) return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  if (desc.texelFormat(binding) != VK_FORMAT_UNDEFINED) return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
  return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

core::Result<Kernel> Kernel::create(const GpuContext& ctx, const KernelDesc& desc) {
  const auto words = shaders::spirv(desc.name);
  if (words.empty()) return core::makeError(core::ErrorCode::Runtime, "no embedded kernel named '" + desc.name + "'");
  if (desc.pushBytes % 4 != 0 || desc.pushBytes > ctx.info().limits.maxPushConstantsSize)
    return core::makeError(core::ErrorCode::Runtime, "kernel '" + desc.name + "': bad push-constant size");
  if (desc.uniformMask >> desc.buffers != 0)
    return core::makeError(core::ErrorCode::Runtime, "kernel '" + desc.name + "': uniform mask names a non-buffer binding");
  for (const KernelDesc::TexelBinding& t : desc.texels)
    if (t.binding >= desc.buffers || (desc.uniformMask >> t.binding) & 1u)
      return core::makeError(core::ErrorCode::Runtime, "kernel '" + desc.name + "': bad texel-buffer binding");
  // The desc's binding count must be the shader's: a pipeline whose layout lacks a binding the shader
  // reads is undefined behaviour (lavapipe died of a bus error), so it is one clear error here.
  const SpirvBindings declared = spirvBindings(words);
  const uint32_t count = desc.buffers + desc.images;
  if (count > kMaxKernelBindings)
    return core::makeError(core::ErrorCode::Runtime, "kernel '" + desc.name + "': more than " +
                                                         std::to_string(kMaxKernelBindings) + " bindings");
  if (declared.malformed) return core::makeError(core::ErrorCode::Runtime, "kernel '" + desc.name + "': malformed SPIR-V");
  if (declared.otherSet)
    return core::makeError(core::ErrorCode::Runtime, "kernel '" + desc.name + "': a binding outside descriptor set 0");
  const uint32_t shaderCount = declared.bindings.empty() ? 0u : declared.bindings.back() + 1u;
  if (shaderCount != count)
    return core::makeError(core::ErrorCode::Runtime, "kernel '" + desc.name + "': " + std::to_string(count) +
                                                         " bindings given, the shader declares bindings 0.." +
                                                         std::to_string(static_cast<int>(shaderCount) - 1));
  Kernel k;
  k.m_device = ctx.device();
  k.m_desc = desc;

  VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  mi.codeSize = words.size() * sizeof(uint32_t);
  mi.pCode = words.data();
  SACCADE_VK_TRY(vkCreateShaderModule(k.m_device, &mi, nullptr, &k.m_module));

  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (uint32_t i = 0; i < desc.buffers + desc.images; ++i) {
    VkDescriptorSetLayoutBinding b{};
    b.binding = i;
    b.descriptorType = i >= desc.buffers ? VK_DESCRIPTOR_TYPE_STORAGE_IMAGE : bufferDescriptorType(desc, i);
    b.descriptorCount = 1;
    b.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    bindings.push_back(b);
  }
  VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  li.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  li.bindingCount = static_cast<uint32_t>(bindings.size());
  li.pBindings = bindings.data();
  SACCADE_VK_TRY(vkCreateDescriptorSetLayout(k.m_device, &li, nullptr, &k.m_setLayout));

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.pushBytes};
  VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &k.m_setLayout;
  pli.pushConstantRangeCount = desc.pushBytes ? 1u : 0u;
  pli.pPushConstantRanges = desc.pushBytes ? &range : nullptr;
  SACCADE_VK_TRY(vkCreatePipelineLayout(k.m_device, &pli, nullptr, &k.m_layout));

  std::vector<VkSpecializationMapEntry> entries;
  std::vector<uint32_t> data;
  for (const auto& s : desc.spec) {
    entries.push_back({s.id, static_cast<uint32_t>(data.size() * sizeof(uint32_t)), sizeof(uint32_t)});
    data.push_back(s.bits);
  }
  VkSpecializationInfo si{static_cast<uint32_t>(entries.size()), entries.data(), data.size() * sizeof(uint32_t),
                          data.data()};
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = k.m_module;
  ci.stage.pName = "main";
  ci.stage.pSpecializationInfo = entries.empty() ? nullptr : &si;
  ci.layout = k.m_layout;
  SACCADE_VK_TRY(vkCreateComputePipelines(k.m_device, VK_NULL_HANDLE, 1, &ci, nullptr, &k.m_pipeline));
  return k;
}

Kernel& Kernel::operator=(Kernel&& o) noexcept {
  if (this != &o) {
    destroy();
    m_device = o.m_device;
    m_desc = std::move(o.m_desc);
    m_module = o.m_module;
    m_setLayout = o.m_setLayout;
    m_layout = o.m_layout;
    m_pipeline = o.m_pipeline;
    o.m_module = VK_NULL_HANDLE;
    o.m_setLayout = VK_NULL_HANDLE;
    o.m_layout = VK_NULL_HANDLE;
    o.m_pipeline = VK_NULL_HANDLE;
  }
  return *this;
}

void Kernel::destroy() {
  if (!m_device) return;
  // Reverse creation order.
  if (m_pipeline) vkDestroyPipeline(m_device, m_pipeline, nullptr);
  if (m_layout) vkDestroyPipelineLayout(m_device, m_layout, nullptr);
  if (m_setLayout) vkDestroyDescriptorSetLayout(m_device, m_setLayout, nullptr);
  if (m_module) vkDestroyShaderModule(m_device, m_module, nullptr);
  m_pipeline = VK_NULL_HANDLE;
  m_layout = VK_NULL_HANDLE;
  m_setLayout = VK_NULL_HANDLE;
  m_module = VK_NULL_HANDLE;
}

}  // namespace saccade::gpu
