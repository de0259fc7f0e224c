# games/: the reference games (deterministic simulation + software renderer + ground truth) and the
# windowed program `saccade-game`. Depends on app/core only.
