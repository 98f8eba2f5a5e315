# tests for engine/collision are added here
