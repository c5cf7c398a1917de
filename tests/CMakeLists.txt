# fedem_add_test(NAME <name> SOURCES <files...> LABELS <kind> <module> [LIBS <targets...>])
# One executable per test file group; every test of it is one CTest entry via gtest discovery.
include(GoogleTest)
function(fedem_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LABELS;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE fedem::fedem GTest::gtest GTest::gtest_main ${T_LIBS})
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  fedem_set_warnings(${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  # Labels come from the folder (LABELS directory property, see fedem_add_test_folder): a
  # label list passed through gtest_discover_tests' PROPERTIES loses all but its first item.
  set_property(DIRECTORY APPEND PROPERTY LABELS ${T_LABELS})
  gtest_discover_tests(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()

# fedem_add_test_folder(KIND <kind> MODULE <module> [LIBS <targets...>])
# Every *_test.cpp file of the calling folder becomes one executable, test_<kind>_<module>_<file>,
# labelled with the kind and the module, so adding a test is adding a file.
function(fedem_add_test_folder)
  cmake_parse_arguments(F "" "KIND;MODULE;TIMEOUT" "LIBS" ${ARGN})
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  foreach(_src ${_tests})
    get_filename_component(_name ${_src} NAME_WE)
    fedem_add_test(NAME test_${F_KIND}_${F_MODULE}_${_name} SOURCES ${_src}
                   LABELS ${F_KIND} ${F_MODULE} LIBS ${F_LIBS} TIMEOUT ${F_TIMEOUT})
  endforeach()
endfunction()

# Each test folder has a CMakeLists.txt calling fedem_add_test_folder; folders appear as the
# modules land.
foreach(kind unit verification stability regression)
  foreach(module de fe coupling io cli)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${module}/CMakeLists.txt)
      add_subdirectory(${kind}/${module})
    endif()
  endforeach()
endforeach()
# Whole cases against reference curves (cases/ci, needs fedem-run).
if(TARGET fedem-run)
  add_subdirectory(regression)
endif()
add_subdirectory(install)
