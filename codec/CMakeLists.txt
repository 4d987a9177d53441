# Transforms, clustering, the linear solver, prediction and quantisation; the encoder and decoder.
add_library(ltmc_codec STATIC
  local_frame.cpp
  kmeans.cpp
  anchors.cpp
  sparse_cholesky_cholmod.cpp
  reconstruction.cpp
  key_frame_coding.cpp
  encoder.cpp
  decoder.cpp)
target_include_directories(ltmc_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(ltmc_codec PUBLIC ltmc_format Eigen3::Eigen PRIVATE draco::draco ${CHOLMOD_LIBRARY})
