# Fuzz targets (issue 3); see README.md here.
#
# LTMC_FUZZ_LIBFUZZER=ON (clang only): fuzz_<name>, a libFuzzer binary per target, with the codec
# libraries instrumented for coverage. Otherwise: fuzz_<name>_replay, the target plus a main()
# that runs it on saved inputs, with the corpus and the regression inputs replayed by ctest.
set(LTMC_FUZZ_TARGETS chunk_reader decoder roundtrip)

if(LTMC_FUZZ_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR
      "LTMC_FUZZ_LIBFUZZER=ON needs clang for C and C++ (found ${CMAKE_C_COMPILER_ID} / ${CMAKE_CXX_COMPILER_ID}); "
      "configure a fresh build directory with e.g. CC=clang-14 CXX=clang++-14 (see fuzz/README.md).")
  endif()
  # libFuzzer steers by coverage of the code under test, so the libraries get the coverage
  # instrumentation too (no libFuzzer runtime: that is linked into the fuzz binaries only).
  # Set from here so that the rest of the build is untouched when fuzzing is off.
  foreach(library ltmc_bitstream ltmc_format ltmc_codec)
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()

foreach(name ${LTMC_FUZZ_TARGETS})
  if(LTMC_FUZZ_LIBFUZZER)
    set(binary fuzz_${name})
    add_executable(${binary} fuzz_${name}.cpp)
    target_compile_options(${binary} PRIVATE -fsanitize=fuzzer)
    target_link_options(${binary} PRIVATE -fsanitize=fuzzer)
    # -runs=0: run every saved input once, no fuzzing.
    set(replay_command $<TARGET_FILE:${binary}> -runs=0)
  else()
    set(binary fuzz_${name}_replay)
    add_executable(${binary} fuzz_${name}.cpp replay_main.cpp)
    set(replay_command $<TARGET_FILE:${binary}>)
  endif()
  target_link_libraries(${binary} PRIVATE ltmc_codec)
  add_test(NAME fuzz_replay_${name}
           COMMAND ${replay_command} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
endforeach()

# Writes the seed corpora (corpus/*): built on demand only, e.g.
#   cmake --build build --target fuzz_make_seed_corpus && build/fuzz/fuzz_make_seed_corpus fuzz/corpus
add_executable(fuzz_make_seed_corpus EXCLUDE_FROM_ALL make_seed_corpus.cpp)
target_link_libraries(fuzz_make_seed_corpus PRIVATE ltmc_codec)
