# tests for engine/replay
