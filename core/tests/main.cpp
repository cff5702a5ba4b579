// The C++ tests' runner (doctest): `ctest` runs it with BIPED_GAITS_FIXTURES set (core/tests/CMakeLists.txt).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
