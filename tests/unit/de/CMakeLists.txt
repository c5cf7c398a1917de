fedem_add_test_folder(KIND unit MODULE de)
# The lane law's AVX-512 form is held to the scalar law compiled as the solver's kernels are:
# without FMA contraction (src/de/CMakeLists.txt).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(contact_law_lanes_test.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
