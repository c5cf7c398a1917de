add_executable(fedem-bench-de bench_de.cpp)
target_link_libraries(fedem-bench-de PRIVATE fedem::fedem fedem::io Boost::program_options)
fedem_set_warnings(fedem-bench-de)
