add_executable(fedem-bench-coupled bench_coupled.cpp slab_case.cpp)
target_link_libraries(fedem-bench-coupled PRIVATE fedem::fedem fedem::io Boost::program_options)
fedem_set_warnings(fedem-bench-coupled)
