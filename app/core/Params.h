// The parameter registry: one declaration per tunable (name, type, default, range, unit, help,
// live or rebuild) drives TOML presets, `--set name=value`, the UI panel and recording headers.
// Names are dotted paths ("fovea.view_distance_cm"); the part before the last dot is the TOML table.
// Thread ownership: one owner thread; the UI edits a copy and hands it over between frames.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/Result.h"

namespace saccade::core {

enum class ParamType { Bool, Int, Float, Choice };
enum class ParamApply { Live, Rebuild };  // Live: next frame; Rebuild: pipelines are recreated

struct ParamSpec {
  std::string name;                    // dotted path, [a-z0-9_.]
  ParamType type = ParamType::Float;
  double defaultValue = 0.0;           // Choice: index into choices; Bool: 0 or 1
  double minValue = 0.0;               // inclusive range (Int/Float only)
  double maxValue = 0.0;
  std::string unit;                    // "px", "ms", "deg", "" ...
  std::string help;                    // one sentence for tooltips and preset comments
  ParamApply apply = ParamApply::Live;
  std::vector<std::string> choices;    // Choice only
};

struct Param {
  ParamSpec spec;
  double value = 0.0;  // current value, same encoding as spec.defaultValue
  bool isDefault() const { return value == spec.defaultValue; }
};

class ParamRegistry {
 public:
  // Declaring twice with an identical spec is allowed (a plugin reloaded); a conflicting spec or a
  // default outside the range is an error.
  Status declare(ParamSpec spec);
  Status declareFloat(std::string name, double def, double lo, double hi, std::string unit,
                      std::string help, ParamApply apply = ParamApply::Live);
  Status declareInt(std::string name, int64_t def, int64_t lo, int64_t hi, std::string unit,
                    std::string help, ParamApply apply = ParamApply::Live);
  Status declareBool(std::string name, bool def, std::string help, ParamApply apply = ParamApply::Live);
  Status declareChoice(std::string name, std::vector<std::string> choices, std::string def,
                       std::string help, ParamApply apply = ParamApply::Live);

  bool has(std::string_view name) const { return m_index.count(std::string(name)) != 0; }
  const Param* find(std::string_view name) const;
  std::span<const Param> params() const { return m_params; }

  // Typed reads; the name must be declared (programmer error otherwise).
  double number(std::string_view name) const;
  float real(std::string_view name) const { return static_cast<float>(number(name)); }
  int64_t integer(std::string_view name) const;
  int integer32(std::string_view name) const { return static_cast<int>(integer(name)); }
  bool flag(std::string_view name) const { return number(name) != 0.0; }
  const std::string& choice(std::string_view name) const;

  // Writes. `source` names where the value came from ("--set", "preset.toml:12") for messages.
  Status setNumber(std::string_view name, double value, std::string_view source = "set");
  Status setFromText(std::string_view name, std::string_view text, std::string_view source = "set");
  // "name=value", as given to --set.
  Status applyOverride(std::string_view assignment);
  Status applyOverrides(std::span<const std::string> assignments);
  void reset(std::string_view name);
  void resetAll();

  // TOML presets. Errors name the file and line: "presets/x.toml:7: unknown parameter 'a.b'".
  Status loadTomlFile(const std::string& path);
  Status loadTomlText(std::string_view text, std::string_view sourceName);
  std::string toToml() const;
  Status saveTomlFile(const std::string& path) const;

  // Bumped by every change of any value; lets consumers notice edits cheaply.
  uint64_t revision() const { return m_revision; }
  // Bumped only by changes of ParamApply::Rebuild parameters.
  uint64_t rebuildRevision() const { return m_rebuildRevision; }

 private:
  Param* findMutable(std::string_view name);
  const Param& get(std::string_view name) const;

  std::vector<Param> m_params;
  std::map<std::string, size_t, std::less<>> m_index;
  uint64_t m_revision = 0;
  uint64_t m_rebuildRevision = 0;
};

// Formats a value of a parameter as TOML/command-line text ("1.5", "true", "\"global\"").
std::string formatParamValue(const Param& p, bool quoteChoice = true);

}  // namespace saccade::core
