# BCM: the 3D bonded-cell method for LAMMPS.
#
# Outer project: registers the package's style headers with LAMMPS, builds LAMMPS from its own
# cmake/ folder with only the packages BCM needs, and compiles the BCM styles into the `lammps`
# target (and so into `lmp`). The LAMMPS-free geometry core is the library `bcm_core`.
cmake_minimum_required(VERSION 3.20)
project(bcm LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BCM_ENABLE_TESTS "Build the BCM unit and integration tests" ON)
option(BCM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(BCM_SANITIZE)
  set(_bcm_san "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
  string(APPEND CMAKE_CXX_FLAGS " ${_bcm_san}")
  string(APPEND CMAKE_C_FLAGS " ${_bcm_san}")
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -fsanitize=address,undefined")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " -fsanitize=address,undefined")
endif()
set(LAMMPS_SOURCE_DIR "" CACHE PATH
    "LAMMPS source tree (the folder holding cmake/ and src/); empty: fetch the pinned Debian source")

# --- the LAMMPS tree -------------------------------------------------------------------------
if(NOT LAMMPS_SOURCE_DIR)
  execute_process(COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/fetch-lammps.sh
                  OUTPUT_VARIABLE _bcm_tree OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _bcm_fetch_rc)
  if(NOT _bcm_fetch_rc EQUAL 0)
    message(FATAL_ERROR "tools/fetch-lammps.sh failed; pass -D LAMMPS_SOURCE_DIR=/path/to/lammps")
  endif()
  set(LAMMPS_SOURCE_DIR "${_bcm_tree}" CACHE PATH "LAMMPS source tree" FORCE)
endif()
get_filename_component(BCM_LAMMPS_ROOT "${LAMMPS_SOURCE_DIR}" ABSOLUTE)
if(NOT EXISTS "${BCM_LAMMPS_ROOT}/cmake/CMakeLists.txt" AND EXISTS "${BCM_LAMMPS_ROOT}/../cmake/CMakeLists.txt")
  get_filename_component(BCM_LAMMPS_ROOT "${BCM_LAMMPS_ROOT}/.." ABSOLUTE)   # given src/
endif()
if(NOT EXISTS "${BCM_LAMMPS_ROOT}/cmake/CMakeLists.txt" OR NOT EXISTS "${BCM_LAMMPS_ROOT}/src/version.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} is not a LAMMPS source tree")
endif()
file(STRINGS "${BCM_LAMMPS_ROOT}/src/version.h" _bcm_lmp_version REGEX "LAMMPS_VERSION")
message(STATUS "BCM: LAMMPS tree ${BCM_LAMMPS_ROOT} (${_bcm_lmp_version})")

# --- dependencies of the core ----------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)

set(BCM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src)
file(GLOB BCM_CORE_SOURCES CONFIGURE_DEPENDS ${BCM_SOURCE_DIR}/core/*.cpp)
add_library(bcm_core STATIC ${BCM_CORE_SOURCES})
set_target_properties(bcm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(bcm_core PUBLIC ${BCM_SOURCE_DIR})
target_link_libraries(bcm_core PUBLIC Eigen3::Eigen CGAL::CGAL)
target_compile_options(bcm_core PRIVATE -Wall -Wextra)

# --- LAMMPS with the BCM styles compiled in --------------------------------------------------
# only the packages BCM needs: MOLECULE (bonds, molecule ids), BPM (bond-breaking machinery),
# BODY (compute body/local: cell vertices for dumps)
set(BUILD_MPI ON CACHE BOOL "" FORCE)
set(BUILD_OMP OFF CACHE BOOL "")
set(BUILD_SHARED_LIBS ON CACHE BOOL "")        # test programs link fast against liblammps.so
set(DOWNLOAD_POTENTIALS OFF CACHE BOOL "" FORCE)
set(PKG_MOLECULE ON CACHE BOOL "" FORCE)
set(PKG_BPM ON CACHE BOOL "" FORCE)
set(PKG_BODY ON CACHE BOOL "" FORCE)
if(EXISTS "${BCM_LAMMPS_ROOT}/src/GRAPHICS")      # dump image moved into a package after 2025
  set(PKG_GRAPHICS ON CACHE BOOL "" FORCE)
endif()

include(${BCM_LAMMPS_ROOT}/cmake/Modules/StyleHeaderUtils.cmake)
RegisterStyles(${BCM_SOURCE_DIR})                  # before LAMMPS writes styles/style_*.h
add_subdirectory(${BCM_LAMMPS_ROOT}/cmake ${CMAKE_BINARY_DIR}/lammps)

file(GLOB BCM_STYLE_SOURCES CONFIGURE_DEPENDS ${BCM_SOURCE_DIR}/[^.]*.cpp)
target_sources(lammps PRIVATE ${BCM_STYLE_SOURCES})
target_include_directories(lammps PRIVATE ${BCM_SOURCE_DIR})
target_link_libraries(lammps PRIVATE bcm_core)

# --- tests -----------------------------------------------------------------------------------
if(BCM_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(unittest ${CMAKE_BINARY_DIR}/bcm-unittest)   # <build>/unittest belongs to LAMMPS
endif()

# --- benchmark of the core's sweep (examples/bench/bench.sh runs it) --------------------------
add_executable(bcm_bench_sweep examples/bench/sweep/bench_sweep.cpp)
target_link_libraries(bcm_bench_sweep PRIVATE bcm_core)
