# tests for engine/physics are added here
