# Client tests (being written).
