# libFuzzer targets, built with clang when FF_BUILD_FUZZERS is ON, in the sanitizer build of
# scripts/setup-and-test.sh (build-sanitize/: the unit tests and the fuzzers from one compilation):
#   bash scripts/configure-sanitize.sh build-sanitize
#   cmake --build build-sanitize --target fuzzers && ctest --test-dir build-sanitize -L fuzz
# Each target links libFuzzer's main and the domain layers, with the readers instrumented (below).
# CTest (label fuzz) *replays* every target over its committed corpus (fuzz/corpus/<target>) and its
# regression inputs (fuzz/regressions/<target>): every input once, in a fixed order, so the result is
# the same on every machine. *Exploration* (random seeds, a time budget, new inputs merged into the
# corpus, findings into the regressions) is scripts/fuzz-explore.sh TARGET SECONDS. Inputs that
# crashed a reader also become cases of the bad-input catalogue (tests/bad_inputs/cases.json),
# which the normal build's test cli.bad_inputs_cli runs.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FF_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# The fuzzers link the domain layers (ff_io brings shell, plan, mesh and base), built once in this
# build tree for the unit tests and the fuzzers alike (CI's sanitizer build). Only the readers'
# own sources carry libFuzzer's coverage instrumentation; the numerics stay as fast as ASan lets them.
set(_reader_sources base/csv.cpp base/isolated_call.cpp base/format_number.cpp base/json_file.cpp mesh/mesh.cpp
    mesh/mesh_io.cpp mesh/mesh_text.cpp mesh/obj_reader.cpp mesh/off_reader.cpp mesh/ply_reader.cpp
    mesh/stl_reader.cpp mesh/mesh_validation.cpp plan/outline.cpp plan/polygon_predicates.cpp plan/dxf_reader.cpp
    plan/plan_mesher.cpp shell/load_map.cpp shell/supports.cpp shell/shell_problem.cpp io/project.cpp
    io/packing_spec.cpp)
list(TRANSFORM _reader_sources PREPEND ${CMAKE_SOURCE_DIR}/formfinding/)
set_source_files_properties(${_reader_sources} DIRECTORY ${CMAKE_SOURCE_DIR}/formfinding
                            PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)

set(FF_FUZZERS project_file_fuzzer outline_fuzzer csv_fuzzer load_map_fuzzer mesh_fuzzer)
add_custom_target(fuzzers)
foreach(f ${FF_FUZZERS})
  add_executable(${f} ${f}.cpp)
  target_include_directories(${f} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${f} PRIVATE ff_io)
  target_compile_options(${f} PRIVATE -fsanitize=fuzzer)
  target_link_options(${f} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers ${f})
  add_test(NAME fuzz.${f}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay.sh $<TARGET_FILE:${f}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${f} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${f}
                   ${CMAKE_CURRENT_BINARY_DIR}/fuzz-work/${f})
  set_tests_properties(fuzz.${f} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
