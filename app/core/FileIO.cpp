// Implementation of the atomic whole-file write (FileIO.h).
#include "core/FileIO.h"

#include <cstdio>
#include <fstream>

namespace saccade::core {

Status writeFileAtomic(const std::string& path, std::string_view bytes, std::string_view what) {
  const std::string tmp = path + ".tmp";
  const std::string cannot = path + ": cannot write " + std::string(what);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return makeError(ErrorCode::BadInput, cannot);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      return makeError(ErrorCode::Runtime, path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return makeError(ErrorCode::BadInput, cannot);
  }
  return {};
}

}  // namespace saccade::core
