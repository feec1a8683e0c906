find_package(benchmark CONFIG REQUIRED)
add_executable(bench_dem_kernels bench_dem_kernels.cpp)
target_link_libraries(bench_dem_kernels PRIVATE pollen_core benchmark::benchmark)
target_include_directories(bench_dem_kernels PRIVATE ${PROJECT_SOURCE_DIR})
