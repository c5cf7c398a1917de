# Micro benchmark: assembled sparse vs element-by-element stiffness product (Google Benchmark).
add_executable(fedem-bench-fe-product stiffness_product_bench.cpp)
target_link_libraries(fedem-bench-fe-product PRIVATE fedem::fedem benchmark::benchmark)
fedem_set_warnings(fedem-bench-fe-product)
