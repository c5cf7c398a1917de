fedem_add_test_folder(KIND unit MODULE cli LIBS fedem::io hdf5::hdf5)
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(_src ${_cli_tests})
  get_filename_component(_name ${_src} NAME_WE)
  target_compile_definitions(test_unit_cli_${_name} PRIVATE FEDEM_RUN_EXE="$<TARGET_FILE:fedem-run>"
                             FEDEM_REFERENCE_EXE="$<TARGET_FILE:fedem-reference>"
                             FEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_unit_cli_${_name} fedem-run fedem-reference)
endforeach()
