# tests for engine/scene are added here
