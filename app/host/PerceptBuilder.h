// PerceptBuilder: turns the pipeline's Blackboard and the source frame into the plain-data
// saccade_percept of the plugin contract (VisionPipeline -> Blackboard -> percept -> agent tick).
// Shared by the headless player, the debugger session and the live loop; no game header.
#pragma once

#include <cstdint>
#include <vector>

#include "core/Blackboard.h"
#include "core/Frame.h"
#include "saccade/agent.h"

namespace saccade::host {

// Builds a percept for the plugin from the pipeline output (arrays owned by the builder).
class PerceptBuilder {
 public:
  // whitePixels: countWhitePixels(frame) when the caller already has it (the live loop counts right
  // after the capture, while the frame is still in the cache); negative: counted here.
  const saccade_percept& build(const core::Blackboard& bb, const core::Frame& frame, int64_t nowNs, int32_t keysHeld,
                               int64_t whitePixels = -1);

 private:
  std::vector<saccade_line> m_lines;
  std::vector<saccade_object> m_objects;
  saccade_percept m_percept{};
};

// Pixels with all of R, G, B >= 250 (saccade_percept::white_pixels).
uint32_t countWhitePixels(const core::Frame& frame);

}  // namespace saccade::host
