find_package(Catch2 CONFIG REQUIRED)
include(Catch)

# The bundled sample: frames 1–40 of pcow (Briceño et al. 2003), exactly as published.
set(LTMC_SAMPLE_ROOT ${CMAKE_BINARY_DIR}/sample)
if(NOT EXISTS ${LTMC_SAMPLE_ROOT}/pcow-excerpt/40.obj)
  file(ARCHIVE_EXTRACT INPUT ${CMAKE_CURRENT_SOURCE_DIR}/data/pcow-excerpt.tar.xz DESTINATION ${LTMC_SAMPLE_ROOT})
endif()

add_executable(ltmc_tests
  test_main.cpp
  test_bitstream.cpp
  test_format.cpp
  test_meshio.cpp
  test_kmeans.cpp
  test_reconstruction.cpp
  test_ldlt_factor.cpp
  test_codec.cpp
  test_mode_count_search.cpp
  test_vectors.cpp
  test_bad_input.cpp
  test_c_api.cpp
  test_c_api_segments.cpp
  test_decoder_prefetch.cpp
  test_encoder_c_api.cpp
  test_encoder_properties.cpp
  test_point_cache.cpp
  test_sequence_join.cpp
  test_segments.cpp
  test_error_heatmap.cpp
  test_residual_modes.cpp
  test_residual_modes_chunk.cpp
  test_significance_split.cpp
  test_intermediate_gop_chunk.cpp
  test_seek_index.cpp
  test_key_frame_connectivity.cpp
  test_live_encoder.cpp
  test_realtime_pace.cpp
  test_bench.cpp
  test_texture_coordinates.cpp
  test_vertex_map_neighbours.cpp)
target_link_libraries(ltmc_tests PRIVATE ltmc_app_common ltmc_bench_methods ltmc ltmc_enc Catch2::Catch2)
target_compile_definitions(ltmc_tests PRIVATE LTMC_SAMPLE_DIR="${LTMC_SAMPLE_ROOT}/pcow-excerpt"
                                              LTMC_VECTORS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/vectors"
                                              LTMC_SOLVER_IS_CHOLMOD=$<STREQUAL:${LTMC_SOLVER},cholmod>)
catch_discover_tests(ltmc_tests)

# Decoders in many threads (issue 24): a thread per file and one more give a serial decode's frames.
# Only libltmc's C API, so `cmake --build B --target test_decoder_threads` builds it alone; with
# -DLTMC_SANITIZE=thread, ThreadSanitizer fails it on a race (.ci/tsan).
add_executable(test_decoder_threads test_decoder_threads.c)
target_link_libraries(test_decoder_threads PRIVATE ltmc Threads::Threads)
if(LTMC_SANITIZE)  # the sanitizer runtimes that libltmc needs are C++ ones
  set_target_properties(test_decoder_threads PROPERTIES LINKER_LANGUAGE CXX)
endif()
# The fourth file's topology changes (format 1.8): two vectors of other meshes joined by ltmc-cat.
add_test(NAME decoder_threads_segmented_file
         COMMAND ltmc-cat ${CMAKE_CURRENT_SOURCE_DIR}/vectors/pcow-5frames-gop3-k8-uv-seam-v1.5.ltmc
                 ${CMAKE_CURRENT_SOURCE_DIR}/vectors/pcow-5frames-gop3-k8-depthfirst-v1.7.ltmc
                 -o ${CMAKE_CURRENT_BINARY_DIR}/decoder-threads-segmented.ltmc -y)
set_tests_properties(decoder_threads_segmented_file PROPERTIES FIXTURES_SETUP decoder_threads_segmented)
add_test(NAME decoders_in_threads_give_the_serial_frames
         COMMAND test_decoder_threads ${CMAKE_CURRENT_SOURCE_DIR}/vectors/pcow-5frames-gop3-k8-rmod-v1.3.ltmc
                 ${CMAKE_CURRENT_SOURCE_DIR}/vectors/pcow-5frames-live-gop3-k8-v1.4.ltmc
                 ${CMAKE_CURRENT_SOURCE_DIR}/vectors/awkward-6frames-gop3-k4.ltmc
                 ${CMAKE_CURRENT_BINARY_DIR}/decoder-threads-segmented.ltmc)
set_tests_properties(decoders_in_threads_give_the_serial_frames PROPERTIES
                     ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66" FIXTURES_REQUIRED decoder_threads_segmented)

# The encoder's threads: the same bytes on 1 and 3 threads; small, so it also runs under TSan.
add_test(NAME encoder_threads_give_the_same_bytes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/encoder_threads.sh $<TARGET_FILE_DIR:ltmc-enc>
                 ${LTMC_SAMPLE_ROOT}/pcow-excerpt)
set_tests_properties(encoder_threads_give_the_same_bytes PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")

# The command-line contract, end to end through the installed tools.
add_test(NAME cli_contract
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_contract.sh $<TARGET_FILE_DIR:ltmc-enc>
                 ${LTMC_SAMPLE_ROOT}/pcow-excerpt)

# Pieces (ltmc-enc --frames), joins (ltmc-cat) and heatmaps (ltmc-eval --heatmap), end to end.
add_test(NAME join_contract
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/join_contract.sh $<TARGET_FILE_DIR:ltmc-enc>
                 ${LTMC_SAMPLE_ROOT}/pcow-excerpt)

# The Slurm recipe (apps/cluster/slurm-encode.sh) on a one-node cluster the test starts and stops
# on 127.0.0.1; skipped where Slurm is not installed (.ci/install-deps --slurm). Only in the
# release build on CHOLMOD: the recipe is a script, and the tools are checked in every build by the
# tests above.
if(NOT LTMC_SANITIZE AND LTMC_SOLVER STREQUAL "cholmod")
  add_test(NAME slurm_recipe_joins_pieces_and_reports_a_failed_piece
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_encode.sh $<TARGET_FILE_DIR:ltmc-enc>
                   ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${PROJECT_SOURCE_DIR}/apps/cluster/slurm-encode.sh)
  set_tests_properties(slurm_recipe_joins_pieces_and_reports_a_failed_piece PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)
endif()

# ltmc-bench end to end on a few frames of the sample: its JSON has every method and sane values.
add_test(NAME bench_json_has_every_method_and_sane_values
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_json.sh $<TARGET_FILE:ltmc-bench> ${LTMC_SAMPLE_ROOT}/pcow-excerpt)

# The second decoder, written from the spec alone (spec/reference), against ltmc-dec. Debian's
# Python first: it is the one with python3-numpy, python3-scipy and python3-zstandard.
find_program(LTMC_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LTMC_SYSTEM_PYTHON3)
  find_program(LTMC_SYSTEM_PYTHON3 NAMES python3 REQUIRED)
endif()
if(NOT LTMC_SANITIZE)  # Python's speed is the same there, and ltmc-dec is checked by the others
  # The reference decoder is ltmc-dec on CHOLMOD; built with Eigen, its output need not hash as
  # the vectors' MANIFEST says.
  set(ltmc_not_reference "")
  if(NOT LTMC_SOLVER STREQUAL "cholmod")
    set(ltmc_not_reference "--not-reference")
  endif()
  add_test(NAME second_decoder_agrees_with_ltmc_dec
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/second_decoder.sh $<TARGET_FILE_DIR:ltmc-enc>
                   ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${LTMC_SYSTEM_PYTHON3} ${ltmc_not_reference})
  # Segments (1.8) in the second decoder: two minutes, so against the reference build alone.
  if(LTMC_SOLVER STREQUAL "cholmod")
    add_test(NAME segments_second_decoder_agrees_with_ltmc_dec
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/segments_second_decoder.sh $<TARGET_FILE_DIR:ltmc-enc>
                     ${LTMC_SYSTEM_PYTHON3})
  endif()
endif()

# Texture coordinates (format 1.5) through the tools: OBJ and PLY out, ltmc-info, ltmc-cat, bad
# texture coordinates refused, a file without them unchanged.
add_test(NAME uv_contract
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/uv/uv_contract.sh $<TARGET_FILE_DIR:ltmc-enc>
                 ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${LTMC_SYSTEM_PYTHON3})

# Test data for topology that changes at key frames: segment_sequence cuts a fixed-connectivity
# sequence into segments, each simplified by meshoptimizer (Debian's libmeshoptimizer-dev) on its
# first frame (tests/tools/segment_sequence.cpp); checked on the sample, plain and textured.
find_package(meshoptimizer CONFIG REQUIRED)
add_executable(segment_sequence tools/segment_sequence.cpp)
target_link_libraries(segment_sequence PRIVATE ltmc_meshio meshoptimizer::meshoptimizer CLI11::CLI11)
add_test(NAME segment_sequence_keeps_one_connectivity_per_segment_and_the_same_bytes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/segment_sequence_test.sh $<TARGET_FILE:segment_sequence>
                 ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${LTMC_SYSTEM_PYTHON3})
add_test(NAME segments_contract
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/segments_contract.sh $<TARGET_FILE_DIR:ltmc-enc>
                 $<TARGET_FILE:segment_sequence> ${LTMC_SAMPLE_ROOT}/pcow-excerpt)
# key_frame_bytes: where an .ltmc file's bytes go, each KEYF split into its fields, for
# tests/bench/per_frame_baseline.sh. A measurement tool, built only when asked for by name.
add_executable(key_frame_bytes EXCLUDE_FROM_ALL tools/key_frame_bytes.cpp)
target_link_libraries(key_frame_bytes PRIVATE ltmc_codec_common)

# The Python module (apps/python), through pytest against ltmc-dec and ltmc-enc. Not in sanitizer
# builds: ctypes dlopens libltmc into a Python without the ASan runtime.
if(NOT LTMC_SANITIZE)
  add_test(NAME python_module
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
                   LTMC_TOOLS=$<TARGET_FILE_DIR:ltmc-dec> LTMC_SAMPLE=${LTMC_SAMPLE_ROOT}/pcow-excerpt
                   LTMC_VECTORS=${CMAKE_CURRENT_SOURCE_DIR}/vectors LTMC_INCLUDE=${PROJECT_SOURCE_DIR}/codec/include
                   ${LTMC_SYSTEM_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/apps/python/tests)
endif()

# Live encoding: producer | ltmc-enc - | ltmc-dec --stream -, with a bounded delay (the producer
# is Python's standard library only).
add_test(NAME live_pipe_plays_with_bounded_delay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live_pipe.sh $<TARGET_FILE_DIR:ltmc-enc>
                 ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${LTMC_SYSTEM_PYTHON3})
# --realtime: the sample paced at twice the rate this build codes it with the whole search; the
# delay must not grow and the target be met (crane at 30 fps: tests/bench/live_realtime.sh).
add_test(NAME live_realtime_keeps_up_with_its_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live_realtime.sh $<TARGET_FILE_DIR:ltmc-enc>
                 ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${LTMC_SYSTEM_PYTHON3})

# Not in sanitizer builds: an instrumented libltmc.a cannot link into a plain consumer, and
# ASan's quarantine keeps freed memory, which is what the memory test measures.
if(NOT LTMC_SANITIZE)
  # The installed package, used from outside as a player would.
  add_test(NAME install_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
                                        ${CMAKE_SOURCE_DIR} ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${LTMC_SYSTEM_PYTHON3})
  add_test(NAME decoder_memory_grows_with_vertices_not_frames
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/memory_test.sh $<TARGET_FILE_DIR:ltmc-enc>
                   ${LTMC_SAMPLE_ROOT}/pcow-excerpt)
  # The same bound at production size: 169 k vertices made from ../shared/data (skipped without it).
  add_test(NAME decoder_memory_within_1kib_per_vertex_at_169k
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/memory_large_test.sh $<TARGET_FILE_DIR:ltmc-enc>
                   ${CMAKE_SOURCE_DIR}/../shared/data ${LTMC_SYSTEM_PYTHON3})
  set_tests_properties(decoder_memory_within_1kib_per_vertex_at_169k PROPERTIES SKIP_RETURN_CODE 77)
  # The encoder's memory: at most 64 bytes more per vertex for each frame of a GOP (issue 33).
  add_test(NAME encoder_memory_grows_at_most_64_bytes_per_vertex_and_frame
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/encoder_memory_test.sh $<TARGET_FILE_DIR:ltmc-enc>
                   ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${LTMC_SYSTEM_PYTHON3})
endif()

# The layers' include rule: nothing in codec/common or codec/decoder includes from codec/encoder,
# decoder and encoder never include each other, and no layer includes one above it.
add_test(NAME layers_include_only_downwards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layer_includes.sh ${CMAKE_SOURCE_DIR})
# The manual: every link, anchor and repository path in README.md and docs/ exists, and docs/cli.md
# names every option of each tool's --help.
add_test(NAME docs_links_paths_and_options_exist
         COMMAND bash ${CMAKE_SOURCE_DIR}/docs/check_links.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE_DIR:ltmc-enc>)

# The Blender add-on (apps/blender), in Blender itself, headless: its zip is made from this build's
# libraries, which must be on Eigen's solver (as the zip carries no SuiteSparse), so in that build
# only, where Blender is installed (.ci/install-deps --blender).
find_program(LTMC_BLENDER blender)
if(LTMC_BLENDER AND LTMC_SOLVER STREQUAL "eigen" AND NOT LTMC_SANITIZE)
  add_test(NAME blender_addon_exports_and_plays
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/run.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE_DIR:ltmc-enc>
                   ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${CMAKE_BINARY_DIR} ${LTMC_SYSTEM_PYTHON3})
  # A new topology every frame (Blender's voxel Remesh), as one-frame segments.
  add_test(NAME remeshed_frames_as_segments_within_half_a_step
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/remesh_test.sh ${CMAKE_SOURCE_DIR}
                   $<TARGET_FILE_DIR:ltmc-enc> ${LTMC_SAMPLE_ROOT}/pcow-excerpt ${LTMC_SYSTEM_PYTHON3})
endif()
