find_path(CMOCKA_INCLUDE_DIR cmocka.h REQUIRED)
find_library(CMOCKA_LIBRARY cmocka REQUIRED)

# One ctest executable per module: lhd_add_unit_test(NAME source...)
function(lhd_add_unit_test name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${LHD_WARNINGS})
  target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE lhdopt_lib ${CMOCKA_LIBRARY} m)
  target_compile_definitions(${name} PRIVATE
    LHD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LHD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    LHD_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch_${name}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1")
endfunction()

file(GLOB LHD_TEST_SOURCES CONFIGURE_DEPENDS test_*.c)
foreach(src ${LHD_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  lhd_add_unit_test(${name} ${src})
endforeach()

# End-to-end CLI tests: each tests/cli/*.sh gets the lhdopt binary, the source dir and a scratch dir.
file(GLOB LHD_CLI_TESTS CONFIGURE_DEPENDS cli/*.sh)
list(REMOVE_ITEM LHD_CLI_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi.sh)
foreach(script ${LHD_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name}
    COMMAND bash ${script} $<TARGET_FILE:lhdopt> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${name})
endforeach()

# Under MPI (docs/mpi.md): the distributed map's unit test on two ranks, and the CLI's doe,
# sensitivity, calibrate and optimize under mpirun against their serial runs. Two ranks on any
# machine (--oversubscribe); root, as in CI, needs Open MPI's consent.
if(LHD_HAVE_MPI)
  set(LHD_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  if(LHD_SANITIZE)
    # Open MPI keeps allocations of its plugins until exit, unloaded and so unnamed in the leak
    # report: no suppression can name them. Memory errors are still checked here; leaks of the
    # same code paths are checked by the serial tests.
    string(APPEND LHD_MPI_ENV ";ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME test_parallel_mpi
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:test_parallel>)
  set_tests_properties(test_parallel_mpi PROPERTIES TIMEOUT 120
    ENVIRONMENT "${LHD_MPI_ENV};OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1")
  add_test(NAME cli_mpi
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi.sh $<TARGET_FILE:lhdopt> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/cli_mpi ${MPIEXEC_EXECUTABLE})
  set_tests_properties(cli_mpi PROPERTIES TIMEOUT 600 ENVIRONMENT "${LHD_MPI_ENV}")
endif()
