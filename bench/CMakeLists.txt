# Google Benchmark kernels. Built with the project (CI builds them), never run as tests.
add_executable(bench_contact_kernel bench_contact_kernel.cpp)
target_link_libraries(bench_contact_kernel PRIVATE stickslip_contact benchmark::benchmark)
