# Lowest layer: bytes, varints, CRC-32C, bounded reading, zstd blocks. No knowledge of chunks or geometry.
add_library(ltmc_bitstream STATIC
  crc32c.cpp
  byte_writer.cpp
  byte_reader.cpp
  byte_source.cpp
  zstd_block.cpp)
target_include_directories(ltmc_bitstream PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ltmc_bitstream PRIVATE zstd::libzstd_shared)
