# app/CLI tests
