// Implementation of the parameter registry (Params.h): validation, --set parsing, TOML in and out.
#include "core/Params.h"
#include "core/FileIO.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

namespace saccade::core {
namespace {

bool validName(std::string_view n) {
  if (n.empty() || n.front() == '.' || n.back() == '.') return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
  });
}

std::string fmtNumber(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep floats floats in TOML
  return s;
}

std::string typeName(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "a boolean";
    case ParamType::Int: return "an integer";
    case ParamType::Float: return "a number";
    case ParamType::Choice: return "a string";
  }
  return "?";
}

std::string rangeText(const ParamSpec& s) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string here.
  const bool isInt = s.type == ParamType::Int;
  std::string out = "[";
  out += isInt ? std::to_string(static_cast<int64_t>(s.minValue)) : fmtNumber(s.minValue);
  out += ", ";
  out += isInt ? std::to_string(static_cast<int64_t>(s.maxValue)) : fmtNumber(s.maxValue);
  out += "]";
  return out;
}

std::string choicesText(const ParamSpec& s) {
  std::string out;
  for (const auto& c : s.choices) out += (out.empty() ? "" : ", ") + c;
  return out;
}

}  // namespace

std::string formatParamValue(const Param& p, bool quoteChoice) {
  switch (p.spec.type) {
    case ParamType::Bool: return p.value != 0.0 ? "true" : "false";
    case ParamType::Int: return std::to_string(static_cast<int64_t>(p.value));
    case ParamType::Float: return fmtNumber(p.value);
    case ParamType::Choice: {
      const auto& c = p.spec.choices[static_cast<size_t>(p.value)];
      return quoteChoice ? "\"" + c + "\"" : c;
    }
  }
  return "";
}

Status ParamRegistry::declare(ParamSpec spec) {
  if (!validName(spec.name))
    return makeError(ErrorCode::Runtime, "invalid parameter name '" + spec.name + "'");
  if (spec.type == ParamType::Bool) { spec.minValue = 0; spec.maxValue = 1; }
  if (spec.type == ParamType::Choice) {
    if (spec.choices.empty())
      return makeError(ErrorCode::Runtime, "parameter '" + spec.name + "' has no choices");
    spec.minValue = 0;
    spec.maxValue = static_cast<double>(spec.choices.size() - 1);
  }
  if (spec.type == ParamType::Int || spec.type == ParamType::Choice || spec.type == ParamType::Bool)
    if (std::floor(spec.defaultValue) != spec.defaultValue)
      return makeError(ErrorCode::Runtime, "parameter '" + spec.name + "' has a fractional default");
  if (!(spec.minValue <= spec.defaultValue && spec.defaultValue <= spec.maxValue))
    return makeError(ErrorCode::Runtime, "parameter '" + spec.name + "' default is outside its range");
  if (const Param* existing = find(spec.name)) {
    const auto& e = existing->spec;
    if (e.type != spec.type || e.defaultValue != spec.defaultValue || e.minValue != spec.minValue ||
        e.maxValue != spec.maxValue || e.choices != spec.choices || e.apply != spec.apply)
      return makeError(ErrorCode::Runtime, "parameter '" + spec.name + "' declared twice differently");
    return {};
  }
  m_index.emplace(spec.name, m_params.size());
  Param p;
  p.value = spec.defaultValue;
  p.spec = std::move(spec);
  m_params.push_back(std::move(p));
  return {};
}

Status ParamRegistry::declareFloat(std::string name, double def, double lo, double hi,
                                   std::string unit, std::string help, ParamApply apply) {
  return declare({std::move(name), ParamType::Float, def, lo, hi, std::move(unit), std::move(help), apply, {}});
}
Status ParamRegistry::declareInt(std::string name, int64_t def, int64_t lo, int64_t hi,
                                 std::string unit, std::string help, ParamApply apply) {
  return declare({std::move(name), ParamType::Int, static_cast<double>(def), static_cast<double>(lo),
                  static_cast<double>(hi), std::move(unit), std::move(help), apply, {}});
}
Status ParamRegistry::declareBool(std::string name, bool def, std::string help, ParamApply apply) {
  return declare({std::move(name), ParamType::Bool, def ? 1.0 : 0.0, 0, 1, "", std::move(help), apply, {}});
}
Status ParamRegistry::declareChoice(std::string name, std::vector<std::string> choices,
                                    std::string def, std::string help, ParamApply apply) {
  auto it = std::find(choices.begin(), choices.end(), def);
  if (it == choices.end())
    return makeError(ErrorCode::Runtime, "parameter '" + name + "' default is not a choice");
  const double idx = static_cast<double>(it - choices.begin());
  return declare({std::move(name), ParamType::Choice, idx, 0, 0, "", std::move(help), apply, std::move(choices)});
}

const Param* ParamRegistry::find(std::string_view name) const {
  auto it = m_index.find(name);
  return it == m_index.end() ? nullptr : &m_params[it->second];
}
Param* ParamRegistry::findMutable(std::string_view name) {
  auto it = m_index.find(name);
  return it == m_index.end() ? nullptr : &m_params[it->second];
}
const Param& ParamRegistry::get(std::string_view name) const {
  const Param* p = find(name);
  assert(p && "parameter not declared");
  return *p;
}

double ParamRegistry::number(std::string_view name) const { return get(name).value; }
int64_t ParamRegistry::integer(std::string_view name) const {
  return static_cast<int64_t>(get(name).value);
}
const std::string& ParamRegistry::choice(std::string_view name) const {
  const Param& p = get(name);
  assert(p.spec.type == ParamType::Choice && "parameter is not a choice");
  return p.spec.choices[static_cast<size_t>(p.value)];
}

Status ParamRegistry::setNumber(std::string_view name, double value, std::string_view source) {
  Param* p = findMutable(name);
  const std::string where(source);
  if (!p) return makeError(ErrorCode::BadInput, where + ": unknown parameter '" + std::string(name) + "'");
  const ParamSpec& s = p->spec;
  if (!std::isfinite(value))
    return makeError(ErrorCode::BadInput, where + ": '" + s.name + "' must be finite");
  if (s.type != ParamType::Float && std::floor(value) != value)
    return makeError(ErrorCode::BadInput, where + ": '" + s.name + "' must be " + typeName(s.type));
  if (value < s.minValue || value > s.maxValue) {
    if (s.type == ParamType::Choice)
      return makeError(ErrorCode::BadInput, where + ": '" + s.name + "' must be one of " + choicesText(s));
    return makeError(ErrorCode::BadInput, where + ": '" + s.name + "' = " + fmtNumber(value) +
                                              " is outside " + rangeText(s) +
                                              (s.unit.empty() ? "" : " " + s.unit));
  }
  if (p->value != value) {
    p->value = value;
    ++m_revision;
    if (s.apply == ParamApply::Rebuild) ++m_rebuildRevision;
  }
  return {};
}

Status ParamRegistry::setFromText(std::string_view name, std::string_view text, std::string_view source) {
  const Param* p = find(name);
  const std::string where(source);
  if (!p) return makeError(ErrorCode::BadInput, where + ": unknown parameter '" + std::string(name) + "'");
  const ParamSpec& s = p->spec;
  auto bad = [&] {
    return makeError(ErrorCode::BadInput, where + ": '" + s.name + "' must be " + typeName(s.type) +
                                              ", got '" + std::string(text) + "'");
  };
  switch (s.type) {
    case ParamType::Bool:
      if (text == "true" || text == "1" || text == "on") return setNumber(name, 1.0, source);
      if (text == "false" || text == "0" || text == "off") return setNumber(name, 0.0, source);
      return bad();
    case ParamType::Int: {
      int64_t v = 0;
      auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return bad();
      return setNumber(name, static_cast<double>(v), source);
    }
    case ParamType::Float: {
      double v = 0;
      auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return bad();
      return setNumber(name, v, source);
    }
    case ParamType::Choice: {
      std::string_view t = text;
      if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
      auto it = std::find(s.choices.begin(), s.choices.end(), t);
      if (it == s.choices.end())
        return makeError(ErrorCode::BadInput, where + ": '" + s.name + "' must be one of " +
                                                  choicesText(s) + ", got '" + std::string(t) + "'");
      return setNumber(name, static_cast<double>(it - s.choices.begin()), source);
    }
  }
  return bad();
}

Status ParamRegistry::applyOverride(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    return makeError(ErrorCode::Usage, "--set: expected name=value, got '" + std::string(assignment) + "'");
  return setFromText(assignment.substr(0, eq), assignment.substr(eq + 1), "--set");
}

Status ParamRegistry::applyOverrides(std::span<const std::string> assignments) {
  for (const auto& a : assignments) SACCADE_TRY(applyOverride(a));
  return {};
}

void ParamRegistry::reset(std::string_view name) {
  if (const Param* p = find(name)) (void)setNumber(name, p->spec.defaultValue, "reset");
}
void ParamRegistry::resetAll() {
  for (const auto& p : m_params) (void)setNumber(p.spec.name, p.spec.defaultValue, "reset");
}

// --- TOML ---------------------------------------------------------------------------------------

namespace {

struct TomlWalker {
  ParamRegistry& reg;
  std::string file;
  // Staged values: a preset applies whole or not at all.
  std::vector<std::pair<std::string, double>> staged;

  std::string at(const toml::node& n) const {
    return file + ":" + std::to_string(n.source().begin.line);
  }

  Status walk(const toml::table& t, const std::string& prefix) {
    for (auto&& [key, node] : t) {
      const std::string name = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      if (const toml::table* sub = node.as_table()) {
        SACCADE_TRY(walk(*sub, name));
        continue;
      }
      const Param* p = reg.find(name);
      if (!p) return makeError(ErrorCode::BadInput, at(node) + ": unknown parameter '" + name + "'");
      SACCADE_TRY(value(*p, node));
    }
    return {};
  }

  Status value(const Param& p, const toml::node& node) {
    const ParamSpec& s = p.spec;
    auto wrong = [&] {
      return makeError(ErrorCode::BadInput, at(node) + ": '" + s.name + "' must be " + typeName(s.type));
    };
    double v = 0;
    switch (s.type) {
      case ParamType::Bool:
        if (!node.is_boolean()) return wrong();
        v = *node.value<bool>() ? 1.0 : 0.0;
        break;
      case ParamType::Int:
        if (!node.is_integer()) return wrong();
        v = static_cast<double>(*node.value<int64_t>());
        break;
      case ParamType::Float:
        if (!node.is_number()) return wrong();
        v = *node.value<double>();
        break;
      case ParamType::Choice: {
        if (!node.is_string()) return wrong();
        const std::string str = *node.value<std::string>();
        auto it = std::find(s.choices.begin(), s.choices.end(), str);
        if (it == s.choices.end())
          return makeError(ErrorCode::BadInput, at(node) + ": '" + s.name + "' must be one of " +
                                                    choicesText(s) + ", got '" + str + "'");
        v = static_cast<double>(it - s.choices.begin());
        break;
      }
    }
    if (v < s.minValue || v > s.maxValue)
      return makeError(ErrorCode::BadInput, at(node) + ": '" + s.name + "' = " + fmtNumber(v) +
                                                " is outside " + rangeText(s) +
                                                (s.unit.empty() ? "" : " " + s.unit));
    staged.emplace_back(s.name, v);
    return {};
  }
};

}  // namespace

Status ParamRegistry::loadTomlText(std::string_view text, std::string_view sourceName) {
  // Debian's toml++ is built with exceptions; the parse error is caught here and becomes a value.
  toml::table parsed;
  try {
    parsed = toml::parse(text, std::string(sourceName));
  } catch (const toml::parse_error& err) {
    return makeError(ErrorCode::BadInput, std::string(sourceName) + ":" +
                                              std::to_string(err.source().begin.line) + ": " +
                                              std::string(err.description()));
  }
  TomlWalker walker{*this, std::string(sourceName), {}};
  SACCADE_TRY(walker.walk(parsed, ""));
  for (const auto& [name, v] : walker.staged) SACCADE_TRY(setNumber(name, v, sourceName));
  return {};
}

Status ParamRegistry::loadTomlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::BadInput, path + ": cannot open preset file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return makeError(ErrorCode::BadInput, path + ": cannot read preset file");
  return loadTomlText(ss.str(), path);
}

std::string ParamRegistry::toToml() const {
  // Group by table (everything before the last dot); tables and keys sorted for stable diffs.
  std::map<std::string, std::vector<const Param*>> tables;
  for (const auto& p : m_params) {
    const auto dot = p.spec.name.rfind('.');
    tables[dot == std::string::npos ? "" : p.spec.name.substr(0, dot)].push_back(&p);
  }
  std::ostringstream out;
  out << "# Saccade parameter preset. Load with --preset FILE; any key may be left out.\n";
  bool first = true;
  for (auto& [table, list] : tables) {
    std::sort(list.begin(), list.end(),
              [](const Param* a, const Param* b) { return a->spec.name < b->spec.name; });
    if (!table.empty()) out << (first ? "\n" : "\n") << "[" << table << "]\n";
    first = false;
    for (const Param* p : list) {
      const auto dot = p->spec.name.rfind('.');
      const std::string key = dot == std::string::npos ? p->spec.name : p->spec.name.substr(dot + 1);
      out << key << " = " << formatParamValue(*p) << "  #";
      if (p->spec.type == ParamType::Int || p->spec.type == ParamType::Float)
        out << " " << rangeText(p->spec);
      if (p->spec.type == ParamType::Choice) out << " {" << choicesText(p->spec) << "}";
      if (!p->spec.unit.empty()) out << " " << p->spec.unit;
      if (p->spec.apply == ParamApply::Rebuild) out << " (rebuild)";
      out << " " << p->spec.help << "\n";
    }
  }
  return out.str();
}

Status ParamRegistry::saveTomlFile(const std::string& path) const {
  return writeFileAtomic(path, toToml(), "preset file");
}

}  // namespace saccade::core
