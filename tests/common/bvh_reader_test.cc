// (being written) malformed-input and feature tests for the reader.
#include "tests/util/test_util.h"
