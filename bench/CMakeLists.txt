find_package(benchmark QUIET)
file(GLOB _bench CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(benchmark_FOUND AND _bench)
  foreach(b ${_bench})
    get_filename_component(name ${b} NAME_WE)
    add_executable(${name} ${b})
    target_link_libraries(${name} PRIVATE formfinding benchmark::benchmark CGAL::CGAL)  # CGAL: randomPointDisk
  endforeach()
endif()
