# tests for engine/tasks
