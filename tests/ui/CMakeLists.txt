# UI tests
