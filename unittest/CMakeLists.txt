# BCM tests: the LAMMPS-free core (fast, no LAMMPS needed) and the LAMMPS styles through
# GoogleTest programs in the spirit of LAMMPS's unittest/commands (a LAMMPS instance per test).
set(BCM_GTEST_SOURCE "/usr/src/googletest" CACHE PATH "GoogleTest sources (Debian package googletest)")
if(NOT TARGET GTest::gtest)
  if(NOT EXISTS "${BCM_GTEST_SOURCE}/CMakeLists.txt")
    message(FATAL_ERROR "GoogleTest sources not found at ${BCM_GTEST_SOURCE} (apt-get install googletest)")
  endif()
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_SHARED_LIBS_SAVED ${BUILD_SHARED_LIBS})
  set(BUILD_SHARED_LIBS OFF)
  add_subdirectory(${BCM_GTEST_SOURCE} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  set(BUILD_SHARED_LIBS ${BUILD_SHARED_LIBS_SAVED})
endif()

add_subdirectory(core)
add_subdirectory(lammps)
