# tests for engine/model are added here
