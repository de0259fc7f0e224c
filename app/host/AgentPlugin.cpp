// AgentPlugin implementation: dlopen/dlsym, ABI checks, host services, reload (see AgentPlugin.h).
#include "host/AgentPlugin.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/Log.h"

namespace saccade::host {
namespace {

namespace fs = std::filesystem;

std::string exeDir() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

bool looksLikePath(const std::string& s) {
  return s.find('/') != std::string::npos || (s.size() > 3 && s.compare(s.size() - 3, 3, ".so") == 0);
}

bool validPluginName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

core::Error pluginError(const std::string& who, const std::string& what, core::ErrorCode code = core::ErrorCode::BadInput) {
  return core::makeError(code, "plugin " + who + ": " + what);
}

// dlerror() text on one line.
std::string lastDlError() {
  const char* e = dlerror();
  std::string s = e ? e : "unknown dlopen error";
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s;
}

}  // namespace

core::Result<std::string> AgentPlugin::resolve(const std::string& nameOrPath) {
  if (looksLikePath(nameOrPath)) {
    std::error_code ec;
    if (!fs::is_regular_file(nameOrPath, ec))
      return pluginError(nameOrPath, "no such file");
    return fs::absolute(nameOrPath, ec).string();
  }
  if (!validPluginName(nameOrPath))
    return pluginError(nameOrPath, "not a plugin name ([a-z0-9_]) or path");
  const std::string file = "libsaccade_agent_" + nameOrPath + ".so";
  std::vector<std::string> dirs{exeDir() + "/lib"};
  if (const char* env = std::getenv("SACCADE_AGENT_PATH")) {
    std::string all = env;
    size_t start = 0;
    while (start <= all.size()) {
      const size_t end = all.find(':', start);
      const std::string d = all.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!d.empty()) dirs.push_back(d);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  std::string searched;
  for (const std::string& d : dirs) {
    const fs::path p = fs::path(d) / file;
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return fs::absolute(p, ec).string();
    searched += (searched.empty() ? "" : ":") + d;
  }
  return pluginError(nameOrPath, file + " not found in " + searched + " (set SACCADE_AGENT_PATH)");
}

AgentPlugin::AgentPlugin(std::string path, core::ParamRegistry& registry, uint64_t seed)
    : m_path(std::move(path)), m_registry(registry), m_seed(seed) {
  m_label = fs::path(m_path).filename().string();
  m_host.struct_size = sizeof(saccade_host);
  m_host.host = this;
  m_host.declare_param = &AgentPlugin::declareParam;
  m_host.get_param = &AgentPlugin::getParam;
  m_host.log = &AgentPlugin::logMessage;
}

AgentPlugin::~AgentPlugin() { close(); }

core::Result<std::unique_ptr<AgentPlugin>> AgentPlugin::load(const std::string& nameOrPath, core::ParamRegistry& registry,
                                                             uint64_t seed) {
  auto path = resolve(nameOrPath);
  if (!path) return path.error();
  std::unique_ptr<AgentPlugin> p(new AgentPlugin(path.value(), registry, seed));
  SACCADE_TRY(p->open());
  return p;
}

core::Status AgentPlugin::open() {
  dlerror();
  m_lib = dlopen(m_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!m_lib) return pluginError(m_label, "cannot load: " + lastDlError());
  dlerror();
  void* sym = dlsym(m_lib, SACCADE_AGENT_ENTRY_SYMBOL);
  if (!sym) {
    close();
    return pluginError(m_label, "no " SACCADE_AGENT_ENTRY_SYMBOL " symbol (not a saccade agent plugin)");
  }
  saccade_agent_entry_fn entry = nullptr;
  static_assert(sizeof(entry) == sizeof(sym));
  std::memcpy(&entry, &sym, sizeof entry);  // object pointer -> function pointer (POSIX guarantees it works)
  const saccade_agent_api* api = entry();
  if (!api) {
    close();
    return pluginError(m_label, SACCADE_AGENT_ENTRY_SYMBOL " returned NULL");
  }
  if (api->abi_version != SACCADE_AGENT_ABI_VERSION) {
    const std::string v = std::to_string(api->abi_version);
    close();
    return pluginError(m_label, "ABI version " + v + ", host speaks " + std::to_string(SACCADE_AGENT_ABI_VERSION));
  }
  if (api->struct_size < sizeof(saccade_agent_api)) {
    const std::string n = std::to_string(api->struct_size);
    close();
    return pluginError(m_label, "API table of " + n + " bytes, host needs " + std::to_string(sizeof(saccade_agent_api)));
  }
  if (!api->name || !api->game || !api->create || !api->destroy || !api->reset || !api->tick) {
    close();
    return pluginError(m_label, "API table has a NULL name, game or function");
  }
  m_api = api;
  m_name = api->name;
  m_game = api->game;
  if (!validPluginName(m_name)) {
    const std::string n = m_name;
    close();
    return pluginError(m_label, "invalid plugin name '" + n + "' ([a-z0-9_])");
  }
  m_label = m_name;
  m_declared.clear();
  m_agent = m_api->create(&m_host, m_seed);
  if (!m_agent) {
    close();
    return pluginError(m_label, "create() failed", core::ErrorCode::Runtime);
  }
  return {};
}

void AgentPlugin::close() {
  if (m_agent && m_api) m_api->destroy(m_agent);
  m_agent = nullptr;
  m_api = nullptr;
  if (m_lib) dlclose(m_lib);
  m_lib = nullptr;
}

core::Status AgentPlugin::reload() {
  close();
  ++m_reloads;
  return open();
}

core::Status AgentPlugin::reset() {
  if (!m_agent) return pluginError(m_label, "not loaded", core::ErrorCode::Runtime);
  m_api->reset(m_agent);
  return {};
}

core::Status AgentPlugin::tick(const saccade_percept& percept, saccade_action& out) {
  if (!m_agent) return pluginError(m_label, "not loaded", core::ErrorCode::Runtime);
  std::memset(&out, 0, sizeof out);
  out.struct_size = sizeof(saccade_action);
  saccade_percept in = percept;
  in.struct_size = sizeof(saccade_percept);
  const int rc = m_api->tick(m_agent, &in, &out);
  if (rc != 0) return pluginError(m_label, "tick failed (" + std::to_string(rc) + ")", core::ErrorCode::Runtime);
  // Never trust counts from the other side of the boundary.
  if (out.key_count > SACCADE_MAX_KEY_EVENTS) out.key_count = SACCADE_MAX_KEY_EVENTS;
  if (out.overlay_count > SACCADE_MAX_OVERLAYS) out.overlay_count = SACCADE_MAX_OVERLAYS;
  if (out.note_count > SACCADE_MAX_NOTES) out.note_count = SACCADE_MAX_NOTES;
  return {};
}

int AgentPlugin::declareParam(void* host, const char* name, int32_t type, double def, double lo, double hi,
                              const char* unit, const char* help) {
  auto* self = static_cast<AgentPlugin*>(host);
  if (!self || !name) return 1;
  const std::string full = "agent." + self->m_name + "." + name;
  const std::string u = unit ? unit : "", h = help ? help : "";
  core::Status s;
  switch (type) {
    case SACCADE_PARAM_BOOL: s = self->m_registry.declareBool(full, def != 0.0, h); break;
    case SACCADE_PARAM_INT:
      s = self->m_registry.declareInt(full, std::llround(def), std::llround(lo), std::llround(hi), u, h);
      break;
    case SACCADE_PARAM_FLOAT: s = self->m_registry.declareFloat(full, def, lo, hi, u, h); break;
    default: s = core::makeError(core::ErrorCode::Runtime, "unknown parameter type " + std::to_string(type)); break;
  }
  if (!s.ok()) {
    core::logWarn("plugin ", self->m_label, ": declare_param '", name, "': ", s.error().message);
    return 1;
  }
  self->m_declared.push_back(full);
  return 0;
}

double AgentPlugin::getParam(void* host, const char* name) {
  auto* self = static_cast<AgentPlugin*>(host);
  if (!self || !name) return std::numeric_limits<double>::quiet_NaN();
  const std::string full = "agent." + self->m_name + "." + name;
  if (!self->m_registry.has(full)) return std::numeric_limits<double>::quiet_NaN();
  return self->m_registry.number(full);
}

void AgentPlugin::logMessage(void* host, int32_t level, const char* message) {
  auto* self = static_cast<AgentPlugin*>(host);
  const core::LogLevel l = level <= 0 ? core::LogLevel::Debug
                           : level == 1 ? core::LogLevel::Info
                           : level == 2 ? core::LogLevel::Warn
                                        : core::LogLevel::Error;
  core::log(l, "plugin ", self ? self->m_label : std::string("?"), ": ", message ? message : "");
}

}  // namespace saccade::host
