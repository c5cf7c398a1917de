# Each module's benchmarks live in their own folder; folders appear as the modules land.
foreach(module de fe coupling)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
