# Fuzz targets (docs/testing.md, "Fuzzing"). Each target is one LLVMFuzzerTestOneInput. The
# normal build links it with replay_main.cpp and ctest replays the committed corpus and every
# regression input; with ECHELON_FUZZ=ON (clang) it is also linked with libFuzzer, and
# scripts/fuzz.sh runs each for a bounded time.
option(ECHELON_FUZZ "Build libFuzzer binaries of the fuzz targets (clang)" OFF)

# echelon_fuzz_target(name source LIBS ... SEEDS dir ...)
function(echelon_fuzz_target name source)
  cmake_parse_arguments(F "" "" "LIBS;SEEDS" ${ARGN})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  add_executable(fuzz_${name}_replay ${source} replay_main.cpp)
  target_link_libraries(fuzz_${name}_replay PRIVATE ${F_LIBS})
  target_compile_definitions(fuzz_${name}_replay PRIVATE ECHELON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # (A target with no regression yet has no folder for them: git keeps no empty folders.)
  if(NOT EXISTS ${regressions})
    set(regressions "")
  endif()
  add_test(NAME fuzz.${name}.corpus_and_regressions
           COMMAND fuzz_${name}_replay ${F_SEEDS} ${regressions})
  if(ECHELON_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
    target_compile_definitions(fuzz_${name} PRIVATE ECHELON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
echelon_fuzz_target(scenario fuzz_scenario.cpp LIBS echelon_common
                    SEEDS ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/tests/data)
echelon_fuzz_target(fll fuzz_fll.cpp LIBS echelon_controllers
                    SEEDS ${PROJECT_SOURCE_DIR}/config/rules ${PROJECT_SOURCE_DIR}/tests/data)
echelon_fuzz_target(torque_csv fuzz_torque_csv.cpp LIBS echelon_common
                    SEEDS ${corpus}/torque_csv ${PROJECT_SOURCE_DIR}/tests/data)
echelon_fuzz_target(request fuzz_request.cpp LIBS echelon_manager SEEDS ${corpus}/request)
echelon_fuzz_target(samples fuzz_samples.cpp LIBS echelon_dds echelon_manager SEEDS ${corpus}/samples)
echelon_fuzz_target(mcap fuzz_mcap.cpp LIBS echelon_common SEEDS ${corpus}/mcap)

add_executable(fuzz_make_corpus make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE echelon_dds)
target_compile_definitions(fuzz_make_corpus PRIVATE ECHELON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
