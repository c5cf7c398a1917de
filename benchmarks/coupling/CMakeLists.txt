add_executable(fedem-bench-coupled bench_coupled.cpp slab_state.cpp)
target_link_libraries(fedem-bench-coupled PRIVATE fedem::fedem Boost::program_options)
fedem_set_warnings(fedem-bench-coupled)
