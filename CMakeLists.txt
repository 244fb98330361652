cmake_minimum_required(VERSION 3.25)
project(MotionWave VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(MW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MW_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MW_BUILD_BENCH "Build the benchmarks in bench/" ON)

# Warnings are errors in the project's own code.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::string concatenation at -O2 as overlapping memcpy (GCC bug 105329), a false positive.
  add_compile_options(-Wno-restrict)
endif()
if(MW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)

# Module headers are included as "module/file.h" from the top of the tree.
set(MW_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(motion)
add_subdirectory(laban)
add_subdirectory(db)
add_subdirectory(segment)
add_subdirectory(index)
add_subdirectory(compose)
add_subdirectory(body)
add_subdirectory(view)
add_subdirectory(cli)

if(MW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
