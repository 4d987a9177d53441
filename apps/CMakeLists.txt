# Command-line tools: argument parsing and file I/O only; the work is in the codec library.
add_subdirectory(meshio)

add_library(ltmc_app_common STATIC app_common.cpp error_heatmap.cpp decoded_error.cpp encode_report.cpp
            raw_frame_reader.cpp)
target_include_directories(ltmc_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ltmc_app_common PUBLIC ltmc_codec_encoder ltmc_codec_decoder ltmc_join ltmc_meshio)

foreach(tool ltmc-enc ltmc-dec ltmc-eval ltmc-info ltmc-cat)
  string(REPLACE "-" "_" source ${tool})
  add_executable(${tool} ${source}.cpp)
  target_link_libraries(${tool} PRIVATE ltmc_app_common CLI11::CLI11)
endforeach()

# ltmc-bench: LTMC beside per-frame Draco and the paper's baselines (apps/bench, one idea per file).
find_package(Spectra CONFIG REQUIRED)
add_library(ltmc_bench_methods STATIC
  bench/bench_report.cpp
  bench/decoder_memory.cpp
  bench/ltmc_method.cpp
  bench/draco_method.cpp
  bench/paper_rate.cpp
  bench/baseline_spectral.cpp
  bench/baseline_global.cpp)
target_include_directories(ltmc_bench_methods PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ltmc_bench_methods PUBLIC ltmc_app_common PRIVATE draco::draco Spectra::Spectra)
add_executable(ltmc-bench ltmc_bench.cpp)
target_link_libraries(ltmc-bench PRIVATE ltmc_bench_methods CLI11::CLI11)

# factorisation_bench: the key frame's system factored each way CHOLMOD and Eigen offer (issue 33,
# tests/bench/factorisation.sh). A measurement tool, built only when asked for by name.
if(LTMC_SOLVER STREQUAL "cholmod")
  add_executable(factorisation_bench EXCLUDE_FROM_ALL bench/factorisation_bench.cpp bench/recording_cholesky.cpp)
  target_include_directories(factorisation_bench PRIVATE bench ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(factorisation_bench PRIVATE ltmc_codec_encoder ltmc_meshio ${CHOLMOD_LIBRARY} ${CMAKE_DL_LIBS})
  # frame_time_bench: where a frame's decode time goes, and the wait for a GOP's first
  # intermediate frame (issue 33, tests/bench/scale.sh). Also built only when asked for by name.
  add_executable(frame_time_bench EXCLUDE_FROM_ALL bench/frame_time_bench.cpp bench/recording_cholesky.cpp)
  target_include_directories(frame_time_bench PRIVATE bench)
  target_link_libraries(frame_time_bench PRIVATE ltmc_codec_decoder ltmc_codec_encoder ltmc_meshio)
endif()

# The example player: C, and only the public C API of the decoder library.
add_executable(ltmc-play ltmc_play.c)
target_link_libraries(ltmc-play PRIVATE ltmc)

include(GNUInstallDirs)
# ltmc-enc's live input goes through the encoder's C API.
target_link_libraries(ltmc-enc PRIVATE ltmc_encoder_c_api)

install(TARGETS ltmc-enc ltmc-dec ltmc-eval ltmc-info ltmc-cat ltmc-bench ltmc-play RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The Slurm recipe, beside the tools it runs (it finds them there).
install(PROGRAMS cluster/slurm-encode.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME ltmc-slurm-encode)
if(LTMC_SANITIZE)
  # The sanitizer runtimes that libltmc needs are C++ ones; the C driver would leave them out.
  set_target_properties(ltmc-play PROPERTIES LINKER_LANGUAGE CXX)
endif()
# The Python module ltmc (ctypes over libltmc and libltmc_enc), put into BUILD/python.
add_subdirectory(python)
