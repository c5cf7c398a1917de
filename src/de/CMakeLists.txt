file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(fedem PRIVATE ${_sources})
# The solver's kernels have an AVX-512VL form (step_kernels.hpp), where FMA is available: no
# contraction, so that every form performs the same IEEE operations (bitwise the same results).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/solver.cpp TARGET_DIRECTORY fedem
                              PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
