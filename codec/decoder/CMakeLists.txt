# The decoder: the sequence decoder that follows the spec's §2 and R9, over the common part, and
# the embeddable library that holds it behind the C API. What a player carries is this folder and
# common/, nothing from encoder/ (tests/layer_includes.sh checks).
add_library(ltmc_codec_decoder STATIC
  sequence_decoder.cpp
  chunk_input.cpp
  gop_decoder.cpp
  key_frame_index.cpp
  key_frame_prefetch.cpp
  shared_vertex_order.cpp
  vertex_normals.cpp)
target_link_libraries(ltmc_codec_decoder PUBLIC ltmc_codec_common Threads::Threads)

# The embeddable decoder: one library holding the C API (include/ltmc/ltmc.h) and the layers
# under it, shared (libltmc.so, exporting only ltmc_* symbols) and static (libltmc.a).
set(LTMC_LIBRARY_SOURCES ltmc_c_api.cpp $<TARGET_OBJECTS:ltmc_bitstream> $<TARGET_OBJECTS:ltmc_format>
                         $<TARGET_OBJECTS:ltmc_codec_common>
                         $<TARGET_OBJECTS:ltmc_codec_decoder>)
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
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/codec/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE draco::draco zstd::libzstd_shared Threads::Threads ${LTMC_SOLVER_LIBRARIES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ltmc)
endforeach()
target_compile_definitions(ltmc_static PUBLIC LTMC_STATIC)
if(EMSCRIPTEN)
  return()
endif()
# LTMC_API (ltmc.h): dllexport while building the DLL; users of the static library get LTMC_STATIC.
set_target_properties(ltmc PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Libraries it needs that are copied beside it (the Blender add-on carries Draco's) are found there.
set_target_properties(ltmc PROPERTIES BUILD_RPATH "\$ORIGIN")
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
install(FILES ${PROJECT_SOURCE_DIR}/codec/include/ltmc/ltmc.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ltmc)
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
