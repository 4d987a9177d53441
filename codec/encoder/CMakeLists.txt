# The encoder, over the common part: GOP placement, the transforms' clustering (k-means on
# principal components), cluster matrices, anchors, key frames through Draco with the vertex map,
# the residual mode fit, a GOP's coding and the target search, and the whole-file and live
# encoders that write the sequence. Players never link it.
add_library(ltmc_codec_encoder STATIC
  kmeans.cpp
  principal_components.cpp
  anchors.cpp
  point_matching.cpp
  key_frame_encoding.cpp
  residual_mode_fit.cpp
  error_measures.cpp
  cluster_matrices.cpp
  gop_coding.cpp
  gop_encoder.cpp
  target_search.cpp
  gop_splitting.cpp
  sequence_writer.cpp
  sequence_start.cpp
  gop_placement.cpp
  sequence_encoder.cpp
  live_encoder.cpp)
target_link_libraries(ltmc_codec_encoder PUBLIC ltmc_codec_common Threads::Threads PRIVATE draco::draco)
