# fedem::io: reading and writing files. yaml-cpp and HDF5 are private to it.
add_library(fedem_io)
add_library(fedem::io ALIAS fedem_io)
set_target_properties(fedem_io PROPERTIES EXPORT_NAME io)
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(fedem_io PRIVATE ${_sources})
target_link_libraries(fedem_io PUBLIC fedem::fedem PRIVATE yaml-cpp hdf5::hdf5)
fedem_set_warnings(fedem_io)
install(TARGETS fedem_io EXPORT fedemIoTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT fedemIoTargets NAMESPACE fedem:: DESTINATION ${FEDEM_INSTALL_CMAKEDIR})
