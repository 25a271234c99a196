# Benchmarks (Google Benchmark). Built with the project, run by hand; figures and the commands
# that reproduce them are in docs/benchmarks.md.
add_executable(bench_collision bench_collision.cpp)
target_compile_definitions(bench_collision PRIVATE PROTOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(bench_collision PRIVATE ${PROJECT_SOURCE_DIR}/sdk/testing/include)
target_link_libraries(bench_collision PRIVATE collision_fcl_core importer_assimp_core benchmark::benchmark)
