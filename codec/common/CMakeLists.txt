# What the decoder and the encoder both use: local frames, the integer prediction both sides form,
# the reconstruction (the solver interface and its backends), applying residual modes, and key
# frames through Draco as the decoder reads them. It includes nothing from decoder/ or encoder/
# (tests/layer_includes.sh checks).
add_library(ltmc_codec_common STATIC
  local_frame.cpp
  ldlt_factor.cpp
  sparse_cholesky.cpp
  sparse_cholesky_eigen.cpp
  vertex_order.cpp
  reconstruction.cpp
  residual_modes.cpp
  draco_points.cpp
  key_frame_decoding.cpp
  vertex_map_neighbours.cpp
  coefficient_order.cpp)
target_include_directories(ltmc_codec_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ltmc_codec_common PUBLIC ltmc_format Eigen3::Eigen PRIVATE draco::draco)
if(LTMC_SOLVER STREQUAL "cholmod")
  target_sources(ltmc_codec_common PRIVATE sparse_cholesky_cholmod.cpp vertex_order_cholmod.cpp)
  target_include_directories(ltmc_codec_common PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(ltmc_codec_common PRIVATE ${CHOLMOD_LIBRARY})
  target_compile_definitions(ltmc_codec_common PRIVATE LTMC_USE_CHOLMOD=1)
else()
  target_compile_definitions(ltmc_codec_common PRIVATE LTMC_USE_CHOLMOD=0)
endif()
