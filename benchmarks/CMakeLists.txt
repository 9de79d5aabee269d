# Benchmark programs print their figures; they are not tests. See docs/benchmarks.md.
add_executable(bench_library bench_library.cpp)
target_link_libraries(bench_library PRIVATE becca::core)
add_executable(bench_world bench_world.cpp)
target_link_libraries(bench_world PRIVATE becca::arm)
add_executable(bench_chains bench_chains.cpp)
target_link_libraries(bench_chains PRIVATE becca::core)
add_executable(bench_world_validation bench_world_validation.cpp)
target_link_libraries(bench_world_validation PRIVATE becca::arm)
