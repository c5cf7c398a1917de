fedem_add_test_folder(KIND unit MODULE io LIBS fedem::io hdf5::hdf5)
if(TARGET test_unit_io_case_schema_test)
  target_compile_definitions(test_unit_io_case_schema_test PRIVATE FEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
