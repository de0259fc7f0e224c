// Whole-file writes that never leave a half-written file behind (temp file + rename), used by
// every writer of presets, models, patch sets and JSON results. Errors name the file.
#pragma once

#include <string>
#include <string_view>

#include "core/Result.h"

namespace saccade::core {

// Writes `bytes` to path.tmp and renames it over `path`. `what` names the file kind in errors:
// "<path>: cannot write <what>" (BadInput) or "<path>: write failed" (Runtime).
Status writeFileAtomic(const std::string& path, std::string_view bytes, std::string_view what);

}  // namespace saccade::core
