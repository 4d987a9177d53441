# The decoder's part of the codec: what libltmc (the C API) needs and nothing more. No encoder,
# k-means, principal components, Spectra or CLI11, so that players, native and WebAssembly, carry
# only this (LTMC_DECODER_ONLY builds just this and the library).
add_library(ltmc_decoding STATIC
  local_frame.cpp
  ldlt_factor.cpp
  sparse_cholesky.cpp
  sparse_cholesky_eigen.cpp
  reconstruction.cpp
  residual_modes.cpp
  draco_points.cpp
  key_frame_coding.cpp
  decoder.cpp)
target_include_directories(ltmc_decoding PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ltmc_decoding PUBLIC ltmc_format Eigen3::Eigen PRIVATE draco::draco)
if(LTMC_SOLVER STREQUAL "cholmod")
  target_sources(ltmc_decoding PRIVATE sparse_cholesky_cholmod.cpp)
  target_include_directories(ltmc_decoding PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(ltmc_decoding PRIVATE ${CHOLMOD_LIBRARY})
  target_compile_definitions(ltmc_decoding PRIVATE LTMC_USE_CHOLMOD=1)
else()
  target_compile_definitions(ltmc_decoding PRIVATE LTMC_USE_CHOLMOD=0)
endif()

# Transforms, clustering, prediction and quantisation: the encoder, over the decoder's part.
if(NOT LTMC_DECODER_ONLY)
  add_library(ltmc_codec STATIC
    kmeans.cpp
    principal_components.cpp
    anchors.cpp
    point_matching.cpp
    key_frame_encoding.cpp
    residual_mode_fit.cpp
    error_measures.cpp
    cluster_matrices.cpp
    gop_encoder.cpp
    sequence_writer.cpp
    sequence_start.cpp
    gop_placement.cpp
    encoder.cpp
    live_encoder.cpp)
  target_link_libraries(ltmc_codec PUBLIC ltmc_decoding Threads::Threads PRIVATE draco::draco)
endif()

# The embeddable decoder: one library holding the C API (include/ltmc/ltmc.h) and the layers
# under it, shared (libltmc.so, exporting only ltmc_* symbols) and static (libltmc.a).
set(LTMC_LIBRARY_SOURCES ltmc_c_api.cpp $<TARGET_OBJECTS:ltmc_bitstream> $<TARGET_OBJECTS:ltmc_format>
                         $<TARGET_OBJECTS:ltmc_decoding>)
# WebAssembly has no shared libraries: the web build (apps/web) links the static one.
if(EMSCRIPTEN)
  set(LTMC_LIBRARY_KINDS STATIC)
else()
  set(LTMC_LIBRARY_KINDS SHARED STATIC)
endif()
foreach(kind ${LTMC_LIBRARY_KINDS})
  if(kind STREQUAL SHARED)
    set(target ltmc)
  else()
    set(target ltmc_static)
  endif()
  add_library(${target} ${kind} ${LTMC_LIBRARY_SOURCES})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${target} PRIVATE draco::draco zstd::libzstd_shared ${LTMC_SOLVER_LIBRARIES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ltmc)
endforeach()
target_compile_definitions(ltmc_static PUBLIC LTMC_STATIC)
if(EMSCRIPTEN)
  return()
endif()
# LTMC_API (ltmc.h): dllexport while building the DLL; users of the static library get LTMC_STATIC.
set_target_properties(ltmc PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_definitions(ltmc PRIVATE LTMC_BUILDING_SHARED)
# Only the C API leaves the shared library: the layers' objects are not built with hidden
# visibility, so a GNU linker version script hides them, where the linker takes one.
include(CheckLinkerFlag)
check_linker_flag(C "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/ltmc.map" LTMC_LINKER_HAS_VERSION_SCRIPT)
if(LTMC_LINKER_HAS_VERSION_SCRIPT)
  target_link_options(ltmc PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/ltmc.map)
  set_target_properties(ltmc PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ltmc.map)
endif()

# Installation: header, both libraries, a CMake package (find_package(ltmc) -> ltmc::ltmc and
# ltmc::ltmc_static) and pkg-config's ltmc.pc.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS ltmc ltmc_static EXPORT ltmcTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/ltmc/ltmc.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ltmc)
install(EXPORT ltmcTargets NAMESPACE ltmc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ltmc)
configure_package_config_file(ltmcConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ltmcConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ltmc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ltmcConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ltmcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ltmcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ltmc)
if(LTMC_SOLVER STREQUAL "cholmod")
  set(LTMC_PC_SOLVER_LIBS -lcholmod)
endif()
configure_file(ltmc.pc.in ${CMAKE_CURRENT_BINARY_DIR}/ltmc.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ltmc.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
