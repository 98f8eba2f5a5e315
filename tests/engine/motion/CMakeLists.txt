# tests for engine/motion are added here
