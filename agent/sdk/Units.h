// Coordinate spaces the SDK works in. Everything in agent/sdk is in *working px* (the resized image
// the vision pipeline sees, 1024x256 by default) and seconds, unless a name says otherwise.
// The source frame is 960x320 screen px (the rooftop game draws its 480x160 logical screen at 2x).
#pragma once

namespace saccade::agent::sdk {

inline constexpr double kDefaultWorkWidth = 1024.0;   // working px
inline constexpr double kDefaultWorkHeight = 256.0;   // working px
inline constexpr double kDefaultFrameWidth = 960.0;   // screen px
inline constexpr double kDefaultFrameHeight = 320.0;  // screen px

// Working px per screen px (horizontal 1024/960 = 1.0667, vertical 256/320 = 0.8).
inline constexpr double kWorkPerScreenX = kDefaultWorkWidth / kDefaultFrameWidth;
inline constexpr double kWorkPerScreenY = kDefaultWorkHeight / kDefaultFrameHeight;
// rooftop only: working px per logical game px (the frame is 2x logical): 2.1333 and 1.6.
inline constexpr double kWorkPerLogicalX = 2.0 * kWorkPerScreenX;
inline constexpr double kWorkPerLogicalY = 2.0 * kWorkPerScreenY;

inline constexpr double kNsPerS = 1e9;
inline double nsToS(long long ns) { return static_cast<double>(ns) / kNsPerS; }

}  // namespace saccade::agent::sdk
