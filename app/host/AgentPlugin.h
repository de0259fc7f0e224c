// AgentPlugin: the host side of the plugin contract (agent/include/saccade/agent.h). Resolves a
// plugin name or path, dlopens it, checks the ABI, creates the instance with the host services
// (parameters in a core::ParamRegistry as "agent.<plugin>.<name>", logging through core::Log),
// and forwards reset/tick. reload() swaps in a rebuilt .so without restarting the host.
// Thread ownership: the frame-loop thread only. Bad plugins give one-line errors, never crashes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/Params.h"
#include "core/Result.h"
#include "saccade/agent.h"

namespace saccade::host {

class AgentPlugin {
 public:
  // nameOrPath: a path (contains '/' or ends in ".so"), or a name like "rooftop" resolved to
  // <dir of the saccade executable>/lib/libsaccade_agent_<name>.so, then each dir of
  // SACCADE_AGENT_PATH (colon-separated). The registry must outlive the plugin.
  static core::Result<std::unique_ptr<AgentPlugin>> load(const std::string& nameOrPath,
                                                         core::ParamRegistry& registry, uint64_t seed = 1);
  static core::Result<std::string> resolve(const std::string& nameOrPath);
  ~AgentPlugin();
  AgentPlugin(const AgentPlugin&) = delete;
  AgentPlugin& operator=(const AgentPlugin&) = delete;

  // Destroys the instance, dlcloses, dlopens the same path again, re-creates (re-declaring params;
  // identical declarations are accepted by the registry). On failure the plugin is unloaded and
  // the error returned; a later reload() may succeed.
  core::Status reload();
  // A new game: the plugin forgets the previous one.
  core::Status reset();
  // One processed frame: zeroes `out`, sets struct sizes, calls the plugin. A non-zero return is
  // a Runtime error ("plugin rooftop: tick failed (1)"); the caller stops the autopilot.
  core::Status tick(const saccade_percept& percept, saccade_action& out);

  bool loaded() const { return m_agent != nullptr; }
  const std::string& name() const { return m_name; }
  const std::string& game() const { return m_game; }
  const std::string& path() const { return m_path; }
  // Full registry names of the parameters this plugin declared.
  const std::vector<std::string>& declaredParams() const { return m_declared; }
  int reloadCount() const { return m_reloads; }

 private:
  AgentPlugin(std::string path, core::ParamRegistry& registry, uint64_t seed);
  core::Status open();
  void close();
  static int declareParam(void* host, const char* name, int32_t type, double def, double lo, double hi,
                          const char* unit, const char* help);
  static double getParam(void* host, const char* name);
  static void logMessage(void* host, int32_t level, const char* message);

  std::string m_path;
  std::string m_label;  // for messages: the file name until the plugin has told its name
  std::string m_name, m_game;
  core::ParamRegistry& m_registry;
  uint64_t m_seed;
  void* m_lib = nullptr;
  const saccade_agent_api* m_api = nullptr;
  void* m_agent = nullptr;
  saccade_host m_host{};
  std::vector<std::string> m_declared;
  int m_reloads = 0;
};

}  // namespace saccade::host
