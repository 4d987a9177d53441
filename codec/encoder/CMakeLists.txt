# The encoder, over the common part: GOP placement, the transforms' clustering (k-means on
# principal components), cluster matrices, anchors, key frames through Draco with the vertex map,
# the residual mode fit, a GOP's coding and the target search, and the whole-file and live
# encoders that write the sequence. Players never link it.
add_library(ltmc_codec_encoder STATIC
  parallel_for.cpp
  kmeans.cpp
  gram_matrix.cpp
  principal_components.cpp
  anchors.cpp
  point_matching.cpp
  key_frame_encoding.cpp
  residual_mode_fit.cpp
  error_measures.cpp
  cluster_matrices.cpp
  gop_frames.cpp
  gop_coding.cpp
  gop_encoder.cpp
  target_search.cpp
  gop_splitting.cpp
  texture_coordinate_coding.cpp
  sequence_writer.cpp
  sequence_start.cpp
  gop_placement.cpp
  encoder_memory.cpp
  sequence_encoder.cpp
  segment_encoding.cpp
  realtime_pace.cpp
  live_encoder.cpp)
target_link_libraries(ltmc_codec_encoder PUBLIC ltmc_codec_common ltmc_join Threads::Threads PRIVATE draco::draco)

# The encoder's C API (include/ltmc/ltmc_encoder.h) over the live encoder, for the tools in this
# build: ltmc-enc's live input goes through it, so everything that tests `ltmc-enc -` tests it.
add_library(ltmc_encoder_c_api STATIC ltmc_encoder_api.cpp)
target_include_directories(ltmc_encoder_c_api PUBLIC ${PROJECT_SOURCE_DIR}/codec/include)
target_link_libraries(ltmc_encoder_c_api PUBLIC ltmc_codec_encoder)

# libltmc_enc, the encoder library that tools embed (libltmc stays the decoder alone): the C API
# and the layers under it, shared (exporting only ltmc_encoder_* symbols) and static.
set(LTMC_ENC_LIBRARY_SOURCES ltmc_encoder_api.cpp $<TARGET_OBJECTS:ltmc_bitstream> $<TARGET_OBJECTS:ltmc_format> $<TARGET_OBJECTS:ltmc_join>
                             $<TARGET_OBJECTS:ltmc_codec_common> $<TARGET_OBJECTS:ltmc_codec_encoder>)
foreach(kind SHARED STATIC)
  if(kind STREQUAL SHARED)
    set(target ltmc_enc)
  else()
    set(target ltmc_enc_static)
  endif()
  add_library(${target} ${kind} ${LTMC_ENC_LIBRARY_SOURCES})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/codec/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR} $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(${target} PRIVATE draco::draco zstd::libzstd_shared Threads::Threads ${LTMC_SOLVER_LIBRARIES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ltmc_enc)
endforeach()
target_compile_definitions(ltmc_enc_static PUBLIC LTMC_STATIC)
set_target_properties(ltmc_enc PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Libraries it needs that are copied beside it (the Blender add-on carries Draco's) are found there.
set_target_properties(ltmc_enc PROPERTIES BUILD_RPATH "\$ORIGIN")
target_compile_definitions(ltmc_enc PRIVATE LTMC_BUILDING_SHARED)
if(LTMC_LINKER_HAS_VERSION_SCRIPT)
  target_link_options(ltmc_enc PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/ltmc_enc.map)
  set_target_properties(ltmc_enc PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ltmc_enc.map)
endif()

include(GNUInstallDirs)
if(LTMC_SOLVER STREQUAL "cholmod")
  set(LTMC_PC_SOLVER_LIBS -lcholmod)
endif()
# Installed beside the decoder's: the header, both libraries in the CMake package (ltmc::ltmc_enc,
# ltmc::ltmc_enc_static) and pkg-config's ltmc_enc.pc.
install(TARGETS ltmc_enc ltmc_enc_static EXPORT ltmcTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/codec/include/ltmc/ltmc_encoder.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ltmc)
configure_file(ltmc_enc.pc.in ${CMAKE_CURRENT_BINARY_DIR}/ltmc_enc.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ltmc_enc.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
