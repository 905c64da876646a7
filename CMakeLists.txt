# lpe: render once, decompose forever. Top-level build: libraries, apps, tests and benchmarks.
cmake_minimum_required(VERSION 3.25)
project(lpe VERSION 0.1.0 LANGUAGES CXX)

if(NOT DEFINED CMAKE_CXX_STANDARD)
    set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LPE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LPE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(LPE_WERROR "Treat compiler warnings as errors" OFF)
option(LPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LPE_CLANG_TIDY "Run clang-tidy while compiling" OFF)
option(LPE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(warnings)
include(sanitize)

if(LPE_CLANG_TIDY)
    find_program(LPE_CLANG_TIDY_EXE NAMES clang-tidy-14 clang-tidy REQUIRED)
    set(CMAKE_CXX_CLANG_TIDY ${LPE_CLANG_TIDY_EXE})
endif()

find_package(CLI11 CONFIG REQUIRED)
include(DebianDeps)
include(GNUInstallDirs)

add_subdirectory(liblpe)
add_subdirectory(libexr)
add_subdirectory(librender)
add_subdirectory(comp)
add_subdirectory(apps)

if(LPE_BUILD_TESTS)
    find_package(GTest CONFIG REQUIRED)
    enable_testing()
    include(GoogleTest)
    add_subdirectory(tests)
endif()

if(LPE_BUILD_BENCH OR LPE_FUZZ)
    add_subdirectory(bench)
endif()
