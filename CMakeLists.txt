cmake_minimum_required(VERSION 3.20)
project(lhdopt VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LHD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LHD_WERROR "Treat warnings as errors" ON)
option(LHD_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang: configure with CC=clang)" OFF)
option(LHD_MPI "Share doe, sensitivity and calibrate between MPI ranks when MPI is found" ON)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(NLopt CONFIG REQUIRED)
find_package(SUNDIALS 6.4 CONFIG REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
find_package(OpenMP REQUIRED COMPONENTS C)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
# The report's figures: PLplot with its cairo drivers (pngcairo, svgcairo; Debian
# libplplot-dev plplot-driver-cairo), used only by reports/plot.c.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
# MPI (Debian libopenmpi-dev openmpi-bin), optional: without it lhdopt runs on one machine and
# behaves the same (docs/mpi.md). Only studies/parallel.c calls MPI.
if(LHD_MPI)
  find_package(MPI COMPONENTS C)
endif()
set(LHD_HAVE_MPI ${MPI_C_FOUND})

set(LHD_WARNINGS -Wall -Wextra -Wshadow -Wconversion -Wmissing-prototypes
    -Wstrict-prototypes -Wpedantic)
if(LHD_WERROR)
  list(APPEND LHD_WARNINGS -Werror)
endif()
if(LHD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LHD_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LHD_FUZZ needs clang's libFuzzer: configure with CC=clang")
  endif()
  # Coverage for libFuzzer and the sanitizers in every layer; only the harnesses link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library, one object library per layer. Each layer sees only its own headers and those of
# the layers it may use (docs/architecture.md): core <- optim <- studies, core <- reports. A
# file that includes a header of a layer it may not use fails to compile. The layers are linked
# into one library, liblhdopt; the CLI (studies/cli) sits on top of all of them.
function(lhd_add_layer name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.c)
  add_library(${name} OBJECT ${sources})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${dir}>)
  target_compile_options(${name} PRIVATE ${LHD_WARNINGS})
  target_compile_definitions(${name} PRIVATE LHD_VERSION="${PROJECT_VERSION}")
endfunction()

lhd_add_layer(lhdopt_core core)
target_link_libraries(lhdopt_core PUBLIC PkgConfig::LAPACKE PkgConfig::OPENBLAS
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixdense_shared OpenMP::OpenMP_C)
lhd_add_layer(lhdopt_optim optim)
target_link_libraries(lhdopt_optim PUBLIC lhdopt_core PRIVATE NLopt::nlopt OpenMP::OpenMP_C)
lhd_add_layer(lhdopt_reports reports)
target_link_libraries(lhdopt_reports PUBLIC lhdopt_core PRIVATE PkgConfig::PLPLOT PkgConfig::FYAML)
lhd_add_layer(lhdopt_studies studies)
target_link_libraries(lhdopt_studies PUBLIC lhdopt_optim PRIVATE PkgConfig::FYAML OpenMP::OpenMP_C)
if(LHD_HAVE_MPI)
  target_link_libraries(lhdopt_studies PRIVATE MPI::MPI_C)
  target_compile_definitions(lhdopt_studies PRIVATE LHD_HAVE_MPI)
endif()

file(GLOB LHD_PUBLIC_HEADERS CONFIGURE_DEPENDS core/lhd_*.h optim/lhd_*.h reports/lhd_*.h studies/lhd_*.h)
add_library(lhdopt_lib
  $<TARGET_OBJECTS:lhdopt_core> $<TARGET_OBJECTS:lhdopt_optim> $<TARGET_OBJECTS:lhdopt_reports>
  $<TARGET_OBJECTS:lhdopt_studies>)
set_target_properties(lhdopt_lib PROPERTIES OUTPUT_NAME lhdopt
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(lhdopt_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/optim>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/reports>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/studies>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lhdopt>)
target_link_libraries(lhdopt_lib
  PUBLIC PkgConfig::LAPACKE PkgConfig::OPENBLAS m
  PRIVATE NLopt::nlopt SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixdense_shared PkgConfig::FYAML PkgConfig::PLPLOT OpenMP::OpenMP_C)
if(LHD_HAVE_MPI)
  target_link_libraries(lhdopt_lib PRIVATE MPI::MPI_C)
endif()
# A shared liblhdopt exports only the lhd_ API (internal helpers stay inside).
if(BUILD_SHARED_LIBS)
  target_link_options(lhdopt_lib PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/lhdopt.map")
endif()

file(GLOB LHD_CLI_SOURCES CONFIGURE_DEPENDS studies/cli/*.c)
add_executable(lhdopt ${LHD_CLI_SOURCES})
target_compile_options(lhdopt PRIVATE ${LHD_WARNINGS})
target_compile_definitions(lhdopt PRIVATE LHD_VERSION="${PROJECT_VERSION}"
  LHD_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/lhdopt" LHD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lhdopt PRIVATE lhdopt_lib OpenMP::OpenMP_C)

add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(LHD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

install(TARGETS lhdopt lhdopt_lib
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${LHD_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lhdopt)
install(DIRECTORY studies/vehicles studies/seats studies/calibration
        DESTINATION ${CMAKE_INSTALL_DATADIR}/lhdopt)
file(GLOB LHD_BUNDLED_STUDIES studies/*.yaml)
install(FILES ${LHD_BUNDLED_STUDIES} DESTINATION ${CMAKE_INSTALL_DATADIR}/lhdopt)
configure_file(cmake/lhdopt.pc.in ${CMAKE_CURRENT_BINARY_DIR}/lhdopt.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lhdopt.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
