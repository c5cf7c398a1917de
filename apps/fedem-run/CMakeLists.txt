# fedem-run: the command-line driver. main.cpp parses options; each job lives in its own file.
add_executable(fedem-run main.cpp demo_pullout_sand.cpp)
target_link_libraries(fedem-run PRIVATE fedem::io Boost::program_options)
fedem_set_warnings(fedem-run)
install(TARGETS fedem-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
