# GPU tests (lavapipe, validation layers on)
