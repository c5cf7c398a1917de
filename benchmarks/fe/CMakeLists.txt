# Micro benchmark: assembled sparse vs element-by-element stiffness product (Google Benchmark).
add_executable(fedem-bench-fe-product stiffness_product_bench.cpp)
target_link_libraries(fedem-bench-fe-product PRIVATE fedem::fedem benchmark::benchmark)
fedem_set_warnings(fedem-bench-fe-product)

# Whole-run throughput: relax the pullout geogrid in a tensile test, print one JSON line.
add_executable(fedem-bench-fe relaxation_bench.cpp)
target_link_libraries(fedem-bench-fe PRIVATE fedem::fedem)
fedem_set_warnings(fedem-bench-fe)
