cmake_minimum_required(VERSION 3.25)
project(sunroute VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Warnings are set per target (see sunroute_warnings) so that third-party headers
# keep their own flags; every target of ours links this interface library.
add_library(sunroute_warnings INTERFACE)
target_compile_options(sunroute_warnings INTERFACE -Wall -Wextra -Wpedantic)
option(SUNROUTE_WERROR "Treat warnings as errors (the test command turns this on)" OFF)
if(SUNROUTE_WERROR)
  target_compile_options(sunroute_warnings INTERFACE -Werror)
endif()

# Fuzzing (docs/RELIABILITY.md, `./dev fuzz`): every library of ours instrumented for libFuzzer
# with ASan and UBSan (a UB report aborts), and fuzz/'s targets as libFuzzer binaries. Clang
# only, in a build directory of its own (build-fuzz); without it fuzz/'s targets are replay
# drivers that the tests run on the seed corpora.
option(SUNROUTE_FUZZ "Build the libFuzzer targets of fuzz/ under ASan and UBSan (clang only)" OFF)
if(SUNROUTE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SUNROUTE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies point inward: core <- geo <- server. core uses the standard library only.
add_subdirectory(core)
add_subdirectory(geo)
add_subdirectory(server)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
