# The compiled evaluation core, biped_gaits.motion._core: C++ against the Pinocchio that the `pin` wheel ships
# (headers, libraries and CMake files under its cmeel.prefix), Eigen from `cmeel-eigen`.
cmake_minimum_required(VERSION 3.18)
project(biped_gaits_core LANGUAGES NONE)
include(CheckLanguage)
check_language(CXX)
if(NOT CMAKE_CXX_COMPILER)
  message(FATAL_ERROR "biped_gaits: its compiled core needs a C++17 compiler: install one (Debian/Ubuntu: "
                      "apt-get install g++), then pip install again")
endif()
enable_language(CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
execute_process(COMMAND "${Python_EXECUTABLE}" -m cmeel cmake OUTPUT_VARIABLE CMEEL_PREFIX
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE CMEEL_FOUND ERROR_QUIET)
if(NOT CMEEL_FOUND EQUAL 0 OR CMEEL_PREFIX STREQUAL "")
  message(FATAL_ERROR "biped_gaits: the `pin` wheel (cmeel) is not importable by ${Python_EXECUTABLE}")
endif()
string(REPLACE ":" ";" CMEEL_PREFIXES "${CMEEL_PREFIX}")

# Pinocchio's own CMake package would also look for urdfdom, coal, OpenMP and their dependencies, none of
# which this module uses: the libraries it links and the definitions of Pinocchio's target are named here.
set(WHEEL_PYTHON "boost_python${Python_VERSION_MAJOR}${Python_VERSION_MINOR}")
foreach(library pinocchio_default eigenpy ${WHEEL_PYTHON})
  find_library(${library}_PATH ${library} PATHS ${CMEEL_PREFIXES} PATH_SUFFIXES lib NO_DEFAULT_PATH REQUIRED)
endforeach()
find_path(EIGEN_INCLUDE Eigen/Core PATHS ${CMEEL_PREFIXES} PATH_SUFFIXES include/eigen3 NO_DEFAULT_PATH)
if(NOT EIGEN_INCLUDE)
  message(FATAL_ERROR "biped_gaits: Eigen's headers are missing: pip install cmeel-eigen")
endif()
find_path(PINOCCHIO_INCLUDE pinocchio/multibody.hpp PATHS ${CMEEL_PREFIXES} PATH_SUFFIXES include
          NO_DEFAULT_PATH REQUIRED)

# The evaluation core, a library of its own: the Python module links it, and so do the C++ tests and the
# benchmark of Pinocchio's floor (core/tests, BIPED_GAITS_CPP_TESTS). It needs Pinocchio, not Python.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS core/src/*.cpp)
add_library(biped_gaits_core STATIC ${CORE_SOURCES})
set_target_properties(biped_gaits_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(biped_gaits_core PUBLIC core/include ${PINOCCHIO_INCLUDE} ${EIGEN_INCLUDE})
target_compile_definitions(biped_gaits_core PUBLIC BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30
                           BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS BOOST_FUSION_INVOKE_MAX_ARITY=12
                           PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION)
target_link_libraries(biped_gaits_core PUBLIC ${pinocchio_default_PATH})

Python_add_library(_core MODULE WITH_SOABI core/bindings/module.cpp)
target_link_libraries(_core PRIVATE biped_gaits_core ${eigenpy_PATH} ${${WHEEL_PYTHON}_PATH} Python::NumPy)
# The wheel's libraries sit in site-packages/cmeel.prefix/lib, beside site-packages/biped_gaits/_core.so.
set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN/../../cmeel.prefix/lib" BUILD_WITH_INSTALL_RPATH ON)
install(TARGETS _core LIBRARY DESTINATION biped_gaits/motion)

option(BIPED_GAITS_CPP_TESTS "Build the C++ tests and the floor benchmark (core/tests; needs doctest)" OFF)
if(BIPED_GAITS_CPP_TESTS)
  enable_testing()
  add_subdirectory(core/tests)
endif()

# biped_gaits.optim._linalg: optim's least-distance QP, non-negative least squares and triangular solves (Eigen, no
# Pinocchio).
file(GLOB OPTIM_SOURCES CONFIGURE_DEPENDS core/optim/*.cpp)
Python_add_library(_linalg MODULE WITH_SOABI ${OPTIM_SOURCES})
target_include_directories(_linalg PRIVATE ${PINOCCHIO_INCLUDE} ${EIGEN_INCLUDE})
target_link_libraries(_linalg PRIVATE ${eigenpy_PATH} ${${WHEEL_PYTHON}_PATH} Python::NumPy)
set_target_properties(_linalg PROPERTIES INSTALL_RPATH "$ORIGIN/../../cmeel.prefix/lib" BUILD_WITH_INSTALL_RPATH ON)
install(TARGETS _linalg LIBRARY DESTINATION biped_gaits/optim)
