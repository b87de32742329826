# Speed benchmark: a generator of fragment-like meshes; bench/run_speed.sh
# times `sherd segment` on them as whole processes.
add_executable(sherd_bench_fragment make_fragment.cpp)
target_link_libraries(sherd_bench_fragment PRIVATE sherd::sherd fmt::fmt sherd_warnings)
set_target_properties(sherd_bench_fragment PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Quality benchmark on labelled synthetic fragments (see bench/README.md).
add_executable(sherd_bench_quality quality.cpp)
target_link_libraries(sherd_bench_quality PRIVATE sherd::sherd sherd_eval fmt::fmt sherd_warnings)
set_target_properties(sherd_bench_quality PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Real scans made finer with noise of fixed size, for the resolution sweep.
add_executable(sherd_bench_subdivide subdivide.cpp)
target_link_libraries(sherd_bench_subdivide PRIVATE sherd::sherd fmt::fmt sherd_warnings)
set_target_properties(sherd_bench_subdivide PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Speed of the pictures (--render, --html) on one mesh, with the allocator
# set up as the CLI sets it (huge pages, memory kept after free).
add_executable(sherd_bench_render render.cpp ../apps/huge_pages.cpp)
target_link_libraries(sherd_bench_render PRIVATE sherd::sherd fmt::fmt sherd_warnings)
set_target_properties(sherd_bench_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
