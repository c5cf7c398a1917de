# The installed package works for an outside project: install fedem into a scratch prefix,
# then configure and build a tiny consumer with find_package(fedem) and run it.
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(_consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer-build)
add_test(NAME install.consumer_builds_against_package
         COMMAND ${CMAKE_COMMAND}
           -DFEDEM_BINARY_DIR=${PROJECT_BINARY_DIR}
           -DPREFIX=${_prefix}
           -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
           -DCONSUMER_BUILD=${_consumer_build}
           -DGENERATOR=${CMAKE_GENERATOR}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.consumer_builds_against_package PROPERTIES LABELS "unit;io" TIMEOUT 600)
