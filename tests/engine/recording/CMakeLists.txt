# tests for engine/recording are added here
