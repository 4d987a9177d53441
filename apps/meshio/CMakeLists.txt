add_library(ltmc_meshio STATIC
  mesh_file.cpp
  mesh_file.h
  mesh_file_common.cpp
  mesh_file_common.h
  obj_file.cpp
  obj_file.h
  ply_file.cpp
  ply_file.h
  text_scan.cpp
  text_scan.h
  frame_list.cpp
  frame_list.h
  point_cache.cpp
  point_cache.h
)
target_include_directories(ltmc_meshio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(ltmc_meshio PUBLIC cxx_std_17)
set_target_properties(ltmc_meshio PROPERTIES CXX_EXTENSIONS OFF)
