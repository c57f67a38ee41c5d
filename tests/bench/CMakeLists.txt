# Benchmarks: scripts/bench NAME runs impasto_bench_NAME, which prints "name: value" lines.
add_executable(impasto_bench_stamping stamping_bench.cpp synthetic_painting.cpp)
target_link_libraries(impasto_bench_stamping PRIVATE impasto_core)
add_executable(impasto_bench_stamping_properties stamping_properties_bench.cpp)
target_link_libraries(impasto_bench_stamping_properties PRIVATE impasto_core)
