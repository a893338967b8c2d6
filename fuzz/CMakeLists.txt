# libFuzzer targets (issue 8), built with clang when FF_BUILD_FUZZERS is ON:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DFF_BUILD_FUZZERS=ON \
#         -DFF_SANITIZE=ON -DFF_BUILD_GUI=OFF -DFF_BUILD_BENCH=OFF -DFF_BUILD_PYTHON=OFF
#   cmake --build build-fuzz --target fuzzers && ctest --test-dir build-fuzz -L fuzz
# Each target links libFuzzer's main and an instrumented copy of the readers (below).
# CTest (label fuzz) *replays* every target over its committed corpus (fuzz/corpus/<target>) and its
# regression inputs (fuzz/regressions/<target>): every input once, in a fixed order, so the result is
# the same on every machine. *Exploration* (random seeds, a time budget, new inputs merged into the
# corpus, findings into the regressions) is scripts/fuzz-explore.sh TARGET SECONDS. Inputs that
# crashed a reader also become cases of the bad-input catalogue (tests/bad_inputs/cases.json),
# which the normal build's test cli.bad_inputs_cli runs.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FF_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# The readers under test and what they need, instrumented for coverage: a library of their own,
# so a fuzz build does not compile the whole formfinding library (OCCT, Ipopt, packing) with clang.
set(_readers project outline dxf_reader isolated_call csv load_map mesh_io mesh supports plan_mesher shell_problem atomic_file format_number)
set(_reader_sources)
foreach(r ${_readers})
  list(APPEND _reader_sources ${CMAKE_SOURCE_DIR}/formfinding/${r}.cpp)
endforeach()
add_library(ff_fuzz_readers STATIC ${_reader_sources})
target_include_directories(ff_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ff_fuzz_readers
  PUBLIC Eigen3::Eigen OpenMeshCore nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE CGAL::CGAL PkgConfig::DXFLIB PNG::PNG)
target_compile_definitions(ff_fuzz_readers PUBLIC _USE_MATH_DEFINES)
target_compile_options(ff_fuzz_readers PRIVATE -fsanitize=fuzzer-no-link)

set(FF_FUZZERS project_file_fuzzer outline_fuzzer csv_fuzzer load_map_fuzzer mesh_fuzzer)
add_custom_target(fuzzers)
foreach(f ${FF_FUZZERS})
  add_executable(${f} ${f}.cpp)
  target_include_directories(${f} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${f} PRIVATE ff_fuzz_readers)
  target_compile_options(${f} PRIVATE -fsanitize=fuzzer)
  target_link_options(${f} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers ${f})
  add_test(NAME fuzz.${f}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay.sh $<TARGET_FILE:${f}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${f} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${f}
                   ${CMAKE_CURRENT_BINARY_DIR}/fuzz-work/${f})
  set_tests_properties(fuzz.${f} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
