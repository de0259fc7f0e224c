// PerceptionLog implementation: CSV writer and strict reader.
#include "sdk/PerceptionLog.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

namespace saccade::agent::sdk {

core::Status PerceptionLogWriter::open(const std::string& path) {
  close();
  m_file = std::fopen(path.c_str(), "wb");
  if (!m_file) return core::makeError(core::ErrorCode::BadInput, path + ": cannot write perception log");
  std::fprintf(m_file, "%s\n%s\n", kPerceptionLogMagic, kPerceptionLogColumns);
  std::fflush(m_file);
  return {};
}

std::string PerceptionLogWriter::formatLine(const PerceptionRecord& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%lld,%d,%.3f,%.3f,%.3f,%.3f,%d,%lld", static_cast<long long>(r.tNs),
                r.runnerFound ? 1 : 0, r.runnerX, r.runnerY, r.scrollY, r.speedPxPerS, r.jumpHeld ? 1 : 0,
                static_cast<long long>(r.pressNs));
  return buf;
}

void PerceptionLogWriter::write(const PerceptionRecord& r) {
  if (!m_file) return;
  const std::string line = formatLine(r);
  std::fprintf(m_file, "%s\n", line.c_str());
  std::fflush(m_file);
}

void PerceptionLogWriter::close() {
  if (m_file) std::fclose(m_file);
  m_file = nullptr;
}

namespace {

template <class T>
bool parseField(std::string_view s, T& out) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.remove_suffix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

core::Result<std::vector<PerceptionRecord>> parsePerceptionLog(const std::string& text, const std::string& src) {
  auto bad = [&](size_t line, const std::string& what) {
    return core::makeError(core::ErrorCode::BadInput, src + ":" + std::to_string(line) + ": " + what);
  };
  std::vector<PerceptionRecord> out;
  std::istringstream in(text);
  std::string line;
  size_t lineNo = 0;
  bool sawMagic = false, sawColumns = false;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (lineNo == 1 && line == kPerceptionLogMagic) sawMagic = true;
      continue;
    }
    if (!sawMagic) return bad(lineNo, "not a saccade perception log (no '" + std::string(kPerceptionLogMagic) + "' line)");
    if (!sawColumns) {
      if (line != kPerceptionLogColumns) return bad(lineNo, "unexpected column header");
      sawColumns = true;
      continue;
    }
    std::vector<std::string_view> f;
    std::string_view rest(line);
    for (;;) {
      const size_t c = rest.find(',');
      f.push_back(rest.substr(0, c));
      if (c == std::string_view::npos) break;
      rest.remove_prefix(c + 1);
    }
    if (f.size() != 8) return bad(lineNo, "expected 8 fields, got " + std::to_string(f.size()));
    PerceptionRecord r;
    long long t = 0, press = 0;
    int found = 0, held = 0;
    if (!parseField(f[0], t) || !parseField(f[1], found) || !parseField(f[2], r.runnerX) ||
        !parseField(f[3], r.runnerY) || !parseField(f[4], r.scrollY) || !parseField(f[5], r.speedPxPerS) ||
        !parseField(f[6], held) || !parseField(f[7], press))
      return bad(lineNo, "malformed field");
    if (!std::isfinite(r.runnerX) || !std::isfinite(r.runnerY) || !std::isfinite(r.scrollY) || !std::isfinite(r.speedPxPerS))
      return bad(lineNo, "non-finite value");
    if (!out.empty() && t < out.back().tNs) return bad(lineNo, "timestamps go backwards");
    r.tNs = t;
    r.runnerFound = found != 0;
    r.jumpHeld = held != 0;
    r.pressNs = press;
    out.push_back(r);
  }
  if (!sawMagic) return core::makeError(core::ErrorCode::BadInput, src + ": not a saccade perception log (empty)");
  return out;
}

core::Result<std::vector<PerceptionRecord>> readPerceptionLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::makeError(core::ErrorCode::BadInput, path + ": cannot open perception log");
  std::stringstream ss;
  ss << in.rdbuf();
  return parsePerceptionLog(ss.str(), path);
}

}  // namespace saccade::agent::sdk
