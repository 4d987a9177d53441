# The .ltmc container: file header, typed chunks and their fields. No geometry maths.
add_library(ltmc_format STATIC
  container.cpp
  chunk_reader.cpp
  sequence_header.cpp
  connectivity_chunk.cpp
  key_frame_chunk.cpp
  block_field.cpp
  significance_split.cpp
  residual_modes_chunk.cpp
  label_changes.cpp
  intermediate_frame_chunk.cpp
  intermediate_gop_chunk.cpp
  seek_index_chunk.cpp
  segment_chunk.cpp
  texture_coordinates_chunk.cpp
  chunk_assembler.cpp)
target_include_directories(ltmc_format PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ltmc_format PUBLIC ltmc_bitstream)

# Joining files without re-encoding (ltmc-cat): a tool's part of the format layer, not the decoder's.
if(NOT LTMC_DECODER_ONLY)
  add_library(ltmc_join STATIC sequence_join.cpp)
  target_link_libraries(ltmc_join PUBLIC ltmc_format)
endif()
