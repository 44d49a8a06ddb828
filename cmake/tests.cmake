# cmake/tests.cmake: tests that span areas (tests/e2e) live here.
