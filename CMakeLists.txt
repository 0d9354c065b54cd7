cmake_minimum_required(VERSION 3.20)
project(guidefield VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)

# Tests, benchmarks and examples are for guidefield's own developers: on when
# guidefield is the top-level project, off when another project adds it as a
# subdirectory (so that a consumer needs neither GoogleTest nor Benchmark).
# (PROJECT_IS_TOP_LEVEL needs CMake 3.21.)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(GF_IS_TOP_LEVEL ON)
else()
  set(GF_IS_TOP_LEVEL OFF)
endif()
option(GF_BUILD_TESTS "Build the GoogleTest suite" ${GF_IS_TOP_LEVEL})
option(GF_BUILD_BENCH "Build the Google Benchmark executables" ${GF_IS_TOP_LEVEL})
option(GF_BUILD_EXAMPLES "Build the example programs" ${GF_IS_TOP_LEVEL})
# The command-line tool (and so CLI11): a project that adds guidefield as a
# subdirectory to use the libraries needs neither.
option(GF_BUILD_TOOLS "Build the guidefield command-line tool" ${GF_IS_TOP_LEVEL})
option(GF_WERROR "Treat warnings as errors" OFF)
# Static libraries unless -DBUILD_SHARED_LIBS=ON. The build type and the
# installed tool's search path for shared libraries are the top-level
# project's to choose.
if(GF_IS_TOP_LEVEL)
  option(BUILD_SHARED_LIBS "Build shared libraries" OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  if(BUILD_SHARED_LIBS AND NOT DEFINED CMAKE_INSTALL_RPATH)
    set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  endif()
endif()

# Every dependency is a Debian package (scripts/install-deps.sh).
find_package(embree 3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(flann REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(GF_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
endif()
find_package(stb REQUIRED)

# Warnings for our own targets only (never fast-math: Embree and the
# reference paths rely on IEEE semantics).
add_library(gf_warnings INTERFACE)
target_compile_options(gf_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(GF_WERROR)
  target_compile_options(gf_warnings INTERFACE -Werror)
endif()

# Sanitizers for guidefield's own code (scripts/sanitize.sh runs both builds):
#   -DGF_SANITIZE=address,undefined   ASan + UBSan (+ LSan), the whole suite
#   -DGF_SANITIZE=thread              TSan, the tests that evaluate in parallel
#   empty (the default)               no sanitizer
# adds -fsanitize=<value> -fno-omit-frame-pointer (and, with undefined,
# -fno-sanitize-recover=undefined: every UB report is fatal) to the compile
# and link flags of every target built here: libraries, tool, tests. Set
# globally rather than through gf_warnings, so that the targets that do not
# link gf_warnings are instrumented too. The dependencies (Embree, TBB,
# Ceres, OpenMesh, FLANN) are Debian's uninstrumented builds: see
# tests/sanitizers/ for what that takes (suppressions, the TBB shim).
set(GF_SANITIZE "" CACHE STRING "Sanitizers for guidefield's own code: empty, address,undefined or thread")
set_property(CACHE GF_SANITIZE PROPERTY STRINGS "" "address,undefined" "thread")
if(GF_SANITIZE)
  if(NOT GF_SANITIZE MATCHES "^(address|undefined|address,undefined|undefined,address|thread)$")
    message(FATAL_ERROR "GF_SANITIZE='${GF_SANITIZE}': expected address,undefined or thread")
  endif()
  add_compile_options(-fsanitize=${GF_SANITIZE} -fno-omit-frame-pointer)
  if(GF_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${GF_SANITIZE})
  # TSan cannot see the synchronisation inside Debian's libtbb: TBB's headers
  # report their hand-offs through ITT (TBB_USE_PROFILING_TOOLS=2), which
  # tests/sanitizers/tbb_tsan.cpp turns into TSan's.
  if(GF_SANITIZE STREQUAL "thread")
    add_compile_definitions(TBB_USE_PROFILING_TOOLS=2)
  endif()
endif()

add_subdirectory(lib)
add_subdirectory(planners)
if(GF_BUILD_TOOLS)
  add_subdirectory(apps)
endif()
if(GF_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# The installed package: find_package(guidefield) gives guidefield::guidefield,
# guidefield::planners and the optional guidefield::{scenes,viz,render,study,experiments}.
include(CMakePackageConfigHelpers)
set(GF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/guidefield)
install(EXPORT guidefieldTargets NAMESPACE guidefield:: DESTINATION ${GF_CMAKE_DIR})
configure_package_config_file(cmake/guidefieldConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/guidefieldConfig.cmake INSTALL_DESTINATION ${GF_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/guidefieldConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/guidefieldConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/guidefieldConfigVersion.cmake DESTINATION ${GF_CMAKE_DIR})
if(GF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
