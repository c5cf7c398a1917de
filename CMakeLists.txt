cmake_minimum_required(VERSION 3.25)
project(fedem VERSION 0.1.0 DESCRIPTION "Coupled finite-discrete element analysis of soil-structure interaction" LANGUAGES C CXX)

# ---- Options -------------------------------------------------------------------------------
set(FEDEM_IS_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(FEDEM_BUILD_TESTS "Build the test suite" ${FEDEM_IS_TOP_LEVEL})
option(FEDEM_BUILD_BENCHMARKS "Build the benchmarks" ${FEDEM_IS_TOP_LEVEL})
option(FEDEM_BUILD_APPS "Build the command-line driver" ON)
option(FEDEM_WITH_OPENMP "Parallelise kernels with OpenMP" ON)
option(FEDEM_WITH_IO "Build fedem::io (YAML cases, HDF5 output)" ON)
# Off by default: a portable x86-64 build runs the same instructions on every CPU, so a case gives
# bitwise the same result on any machine with the same compiler (the regression references in
# cases/ci were made so). -march=native lets FMA contraction and Eigen's vector width follow the
# build machine's CPU: faster, but a granular run then drifts to a different sample arrangement
# from one CPU model to the next (session 3 measured 871 against 875 spheres in the CI pullout).
option(FEDEM_NATIVE "Optimise for the build machine's CPU (-march=native): faster, results differ between CPU models" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable (apps, tests, benchmarks) lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

include(GNUInstallDirs)
set(FEDEM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fedem)
include(cmake/FedemWarnings.cmake)

# ---- Dependencies (all Debian 12 packages; nothing downloaded) ------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(FEDEM_WITH_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# ---- The physics library: fedem::fedem (needs only Eigen, and OpenMP if enabled) -----------
add_library(fedem)
add_library(fedem::fedem ALIAS fedem)
set_target_properties(fedem PROPERTIES EXPORT_NAME fedem OUTPUT_NAME fedem
                                       VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(fedem PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                        $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(fedem PUBLIC cxx_std_20)
target_link_libraries(fedem PUBLIC Eigen3::Eigen)
if(FEDEM_WITH_OPENMP)
  target_link_libraries(fedem PUBLIC OpenMP::OpenMP_CXX)
endif()
fedem_set_warnings(fedem)
if(FEDEM_NATIVE)
  # AVX-512 is left out: GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen's
  # AVX-512 kernels; AVX2 and FMA stay on.
  # PUBLIC: Eigen's fixed-size types (Mat6 in ElasticMaterial, held by RelaxationSolver) are
  # 32-byte aligned under AVX but 16-byte aligned without, so code that includes fedem's headers
  # must be compiled with the same flags or class layouts differ (heap corruption).
  target_compile_options(fedem PUBLIC -march=native -mno-avx512f)
endif()

configure_file(cmake/build_info.hpp.in ${PROJECT_BINARY_DIR}/include/fedem/build_info.hpp @ONLY)

add_subdirectory(src/de)
add_subdirectory(src/fe)
add_subdirectory(src/coupling)
add_subdirectory(src/scene)

# ---- The I/O library: fedem::io (yaml-cpp and HDF5 stay private to it) ---------------------
if(FEDEM_WITH_IO)
  find_package(yaml-cpp REQUIRED)
  find_package(HDF5 REQUIRED COMPONENTS C)
  add_subdirectory(src/io)
endif()

if(FEDEM_BUILD_APPS AND FEDEM_WITH_IO)
  find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
  add_subdirectory(apps/fedem-run)
  add_subdirectory(apps/fedem-reference)
endif()

# ---- Tests and benchmarks (only when fedem is the top-level project) -----------------------
if(FEDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(FEDEM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# ---- Install and CMake package -------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS fedem EXPORT fedemTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/fedem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/fedem/build_info.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fedem)
install(EXPORT fedemTargets NAMESPACE fedem:: DESTINATION ${FEDEM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/fedemConfig.cmake.in ${PROJECT_BINARY_DIR}/fedemConfig.cmake
                              INSTALL_DESTINATION ${FEDEM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fedemConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fedemConfig.cmake ${PROJECT_BINARY_DIR}/fedemConfigVersion.cmake
        DESTINATION ${FEDEM_INSTALL_CMAKEDIR})
