fedem_add_test_folder(KIND verification MODULE io LIBS fedem::io hdf5::hdf5)
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(_src ${_cli_tests})
  get_filename_component(_name ${_src} NAME_WE)
  target_compile_definitions(test_verification_io_${_name} PRIVATE FEDEM_RUN_EXE="$<TARGET_FILE:fedem-run>"
                             FEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_verification_io_${_name} fedem-run)
endforeach()
