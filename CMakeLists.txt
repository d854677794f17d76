cmake_minimum_required(VERSION 3.25)
project(cloudtools
    VERSION 0.1.0
    DESCRIPTION "Physically based cloud pictures: generator, renderer, fly-through"
    LANGUAGES C)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
    message(FATAL_ERROR "Build outside the source tree: cmake -S . -B build (or cmake --preset dev)")
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CLOUD_WERROR "Treat warnings as errors (CI)" OFF)
option(CLOUD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CLOUD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(CLOUD_MAN_PAGES "Generate man pages with help2man" ON)
option(CLOUD_VDB "Read and write OpenVDB files (libopenvdb-dev, C++)" ON)

include(GNUInstallDirs)
include(CTest)
include(cmake/CloudWarnings.cmake)

if(CLOUD_FUZZ)
    if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "CLOUD_FUZZ needs clang (cmake --preset fuzz)")
    endif()
    # Coverage for libFuzzer in every library the targets link, sanitizers everywhere.
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: Debian packages, found the standard way. Later parts add GLFW, OSMesa and
# OpenEXR here in the same pattern.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CGLM REQUIRED IMPORTED_TARGET cglm)
find_package(OpenEXR 3.1 REQUIRED CONFIG)
find_package(PNG REQUIRED)
find_package(OpenMP COMPONENTS C)
# The fly-through: GLFW for the window (it loads libGL itself), the GL headers for types
# and constants; OSMesa is opened at run time for --headless, so nothing links libGL.
find_package(glfw3 3.3 REQUIRED CONFIG)
find_path(GL_HEADERS GL/gl.h REQUIRED)
find_library(MATH_LIBRARY m REQUIRED)
# OpenVDB (C++17) for .vdb density files, in src/core/vdb.cpp behind a C interface. Found
# by its files: Debian's FindOpenVDB wants Boost components the headers do not need.
if(CLOUD_VDB)
    enable_language(CXX)
    set(CMAKE_CXX_STANDARD 17)
    set(CMAKE_CXX_STANDARD_REQUIRED ON)
    set(CMAKE_CXX_EXTENSIONS OFF)
    find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
    find_path(BOOST_INCLUDE_DIR boost/numeric/conversion/conversion_traits.hpp REQUIRED)
    find_library(OPENVDB_LIBRARY openvdb REQUIRED)
    find_library(TBB_LIBRARY tbb REQUIRED)
    find_library(IMATH_LIBRARY NAMES Imath-3_1 Imath REQUIRED)
endif()

add_subdirectory(src/core)
add_subdirectory(src/parsers)
add_subdirectory(src/generator)
add_subdirectory(src/renderer)
add_subdirectory(src/tools)
add_subdirectory(src/scene)

if(BUILD_TESTING)
    add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
add_subdirectory(bench)
add_subdirectory(man)
