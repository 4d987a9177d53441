# Fuzz targets (issue 3); see README.md here.
#
# LTMC_FUZZ_LIBFUZZER=ON (clang only): fuzz_<name>, a libFuzzer binary per target. Otherwise:
# fuzz_<name>_replay, the target plus a main() that runs it on saved inputs. Either way ctest's
# fuzz_replay_<name> runs the target on corpus/<name> and regressions/<name>.
set(LTMC_FUZZ_TARGETS chunk_reader decoder roundtrip encoder)
# Targets that go through the C APIs, as a tool does: the encoder's library and the decoder's
# C API (its one source; libltmc_static would bring second copies of the layers).
set(LTMC_FUZZ_C_API_TARGETS encoder)
# Targets whose inputs are .ltmc streams: their libFuzzer binaries mutate inputs as chunks and zstd
# blocks (structure_mutator.h, LLVMFuzzerCustomMutator; it calls LLVMFuzzerMutate, so never in a
# replay build). LTMC_FUZZ_PLAIN_MUTATOR=1 in the environment turns it back to byte mutations.
set(LTMC_FUZZ_STREAM_TARGETS chunk_reader decoder)

if(LTMC_FUZZ_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR
      "LTMC_FUZZ_LIBFUZZER=ON needs clang for C and C++ (found ${CMAKE_C_COMPILER_ID} / ${CMAKE_CXX_COMPILER_ID}); "
      "configure a fresh build directory with e.g. CC=clang-14 CXX=clang++-14 (see fuzz/README.md).")
  endif()
  # libFuzzer steers by the coverage of the code under test, so the fuzz binaries link a private,
  # coverage-instrumented build of the libraries (-fsanitize=fuzzer-no-link). The real libraries,
  # and everything built from them (tools, tests, libltmc), stay uninstrumented: they need no
  # libFuzzer runtime, and a fuzz build directory produces the same tools as any other.
  # Every library the targets reach: a library left out (as the decoder's part once was, when it
  # was first split off the encoder's) is linked uninstrumented and pulls in uninstrumented copies of the layers below it,
  # so that libFuzzer sees no coverage of it.
  set(ltmc_fuzz_libraries ltmc_bitstream ltmc_format ltmc_codec_common ltmc_codec_decoder ltmc_codec_encoder
                           ltmc_encoder_c_api)
  set(ltmc_fuzz_sources)
  set(ltmc_fuzz_dependencies)
  foreach(library ${ltmc_fuzz_libraries})
    get_target_property(sources ${library} SOURCES)
    get_target_property(source_dir ${library} SOURCE_DIR)
    foreach(source ${sources})
      if(NOT IS_ABSOLUTE "${source}")
        set(source "${source_dir}/${source}")
      endif()
      list(APPEND ltmc_fuzz_sources "${source}")
    endforeach()
    get_target_property(dependencies ${library} LINK_LIBRARIES)
    if(dependencies)
      list(APPEND ltmc_fuzz_dependencies ${dependencies})
    endif()
  endforeach()
  list(REMOVE_ITEM ltmc_fuzz_dependencies ${ltmc_fuzz_libraries})
  list(REMOVE_DUPLICATES ltmc_fuzz_dependencies)
  list(APPEND ltmc_fuzz_sources ${PROJECT_SOURCE_DIR}/codec/decoder/ltmc_c_api.cpp)
  add_library(ltmc_fuzz_instrumented STATIC ${ltmc_fuzz_sources})
  foreach(library ${ltmc_fuzz_libraries})
    # The libraries' own settings, read at generation time so later edits carry over.
    target_include_directories(ltmc_fuzz_instrumented PUBLIC $<TARGET_PROPERTY:${library},INCLUDE_DIRECTORIES>)
    target_compile_definitions(ltmc_fuzz_instrumented PRIVATE $<TARGET_PROPERTY:${library},COMPILE_DEFINITIONS>)
    target_compile_options(ltmc_fuzz_instrumented PRIVATE $<TARGET_PROPERTY:${library},COMPILE_OPTIONS>)
  endforeach()
  target_link_libraries(ltmc_fuzz_instrumented PUBLIC ${ltmc_fuzz_dependencies})
  target_compile_options(ltmc_fuzz_instrumented PRIVATE -fsanitize=fuzzer-no-link)
endif()

foreach(name ${LTMC_FUZZ_TARGETS})
  if(LTMC_FUZZ_LIBFUZZER)
    set(binary fuzz_${name})
    add_executable(${binary} fuzz_${name}.cpp)
    target_compile_options(${binary} PRIVATE -fsanitize=fuzzer)
    target_link_options(${binary} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${binary} PRIVATE ltmc_fuzz_instrumented)
    if(name IN_LIST LTMC_FUZZ_STREAM_TARGETS)
      target_compile_definitions(${binary} PRIVATE LTMC_FUZZ_STRUCTURE_MUTATOR)
    endif()
    # -runs=0: run every saved input once, no fuzzing.
    set(replay_command $<TARGET_FILE:${binary}> -runs=0)
  else()
    set(binary fuzz_${name}_replay)
    add_executable(${binary} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(${binary} PRIVATE ltmc_codec_encoder ltmc_codec_decoder)
    if(name IN_LIST LTMC_FUZZ_C_API_TARGETS)
      target_sources(${binary} PRIVATE ${PROJECT_SOURCE_DIR}/codec/decoder/ltmc_c_api.cpp)
      target_link_libraries(${binary} PRIVATE ltmc_encoder_c_api)
    endif()
    set(replay_command $<TARGET_FILE:${binary}>)
  endif()
  add_test(NAME fuzz_replay_${name}
           COMMAND ${replay_command} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
endforeach()

# Writes the seed corpora (corpus/*): built on demand only, e.g.
#   cmake --build build --target fuzz_make_seed_corpus && build/fuzz/fuzz_make_seed_corpus fuzz/corpus
add_executable(fuzz_make_seed_corpus EXCLUDE_FROM_ALL make_seed_corpus.cpp)
target_link_libraries(fuzz_make_seed_corpus PRIVATE ltmc_codec_encoder ltmc_codec_decoder)
