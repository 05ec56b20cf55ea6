# Server tests (being written).
