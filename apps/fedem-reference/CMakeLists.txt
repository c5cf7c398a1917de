# fedem-reference: writes a reference curve CSV (x, y series) from a fedem-run output file.
add_executable(fedem-reference main.cpp)
target_link_libraries(fedem-reference PRIVATE fedem::io Boost::program_options)
fedem_set_warnings(fedem-reference)
install(TARGETS fedem-reference RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
