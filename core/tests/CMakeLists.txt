# The C++ tests (doctest, through CTest) and the benchmarks of Pinocchio's floor and of the column products, on the
# library biped_gaits_core.
# Their robots are written by the Python package (write_fixtures.py, the CTest fixture `models`).
find_package(doctest REQUIRED)  # Debian/Ubuntu: apt-get install doctest-dev
string(REPLACE ":" "/lib;" WHEEL_LIBS "${CMEEL_PREFIX}/lib")

add_library(fixtures STATIC fixture.cpp)
target_include_directories(fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fixtures PUBLIC biped_gaits_core)
add_executable(core_tests main.cpp allocations.cpp double_support.cpp flat_foot.cpp half_step.cpp held_state.cpp impact.cpp
                          no_allocation.cpp toe_path.cpp)
target_link_libraries(core_tests PRIVATE fixtures doctest::doctest)
add_executable(floor_benchmark ../bench/floor.cpp)
target_link_libraries(floor_benchmark PRIVATE fixtures)
add_executable(products_benchmark ../bench/products.cpp)
target_link_libraries(products_benchmark PRIVATE biped_gaits_core)
set_target_properties(core_tests floor_benchmark products_benchmark PROPERTIES BUILD_RPATH "${WHEEL_LIBS}")

set(FIXTURES "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_test(NAME write_fixtures COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/write_fixtures.py ${FIXTURES})
set_tests_properties(write_fixtures PROPERTIES FIXTURES_SETUP models)
add_test(NAME core_tests COMMAND core_tests)
add_test(NAME floor_benchmark COMMAND floor_benchmark)
add_test(NAME products_benchmark COMMAND products_benchmark)
set_tests_properties(core_tests floor_benchmark PROPERTIES FIXTURES_REQUIRED models
                     ENVIRONMENT "BIPED_GAITS_FIXTURES=${FIXTURES}")
