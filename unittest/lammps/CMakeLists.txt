# LAMMPS-level tests: GoogleTest programs using LAMMPS's LAMMPSTest fixture
# (<lammps>/unittest/testing/core.h), each run on 1 and on 2 MPI ranks.
find_package(MPI REQUIRED COMPONENTS CXX)
file(GLOB BCM_LAMMPS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${BCM_LAMMPS_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bcm_${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  target_include_directories(bcm_${name} PRIVATE ${BCM_LAMMPS_ROOT}/unittest ${BCM_SOURCE_DIR}
                             ${BCM_LAMMPS_ROOT}/src ${CMAKE_BINARY_DIR}/lammps/styles)
  target_link_libraries(bcm_${name} PRIVATE lammps bcm_core GTest::gmock)
  target_compile_definitions(bcm_${name} PRIVATE BCM_POTENTIALS_DIR="${CMAKE_SOURCE_DIR}/potentials"
                             BCM_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples"
                             BCM_LMP_BINARY="$<TARGET_FILE:lmp>" BCM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(bcm_${name} lmp)
  set(_wd ${CMAKE_CURRENT_BINARY_DIR}/${name})
  file(MAKE_DIRECTORY ${_wd})
  add_test(NAME BCM:lammps:${name} COMMAND bcm_${name} WORKING_DIRECTORY ${_wd})
  if(name STREQUAL "test_fix_bcm_nscd")
    add_test(NAME BCM:lammps:${name}:np4
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 4 --oversubscribe ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:bcm_${name}> --gtest_filter=*PackingIsTheSame* ${MPIEXEC_POSTFLAGS}
             WORKING_DIRECTORY ${_wd})
    set_tests_properties(BCM:lammps:${name}:np4 PROPERTIES TIMEOUT 1200
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endif()
  add_test(NAME BCM:lammps:${name}:np2
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:bcm_${name}> ${MPIEXEC_POSTFLAGS}
           WORKING_DIRECTORY ${_wd})
  set_tests_properties(BCM:lammps:${name} BCM:lammps:${name}:np2 PROPERTIES TIMEOUT 1200
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()
