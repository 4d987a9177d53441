cmake_minimum_required(VERSION 3.18)
# The library's version lives in one place, the C header's LTMC_VERSION_* macros.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/codec/include/ltmc/ltmc.h LTMC_VERSION_LINES
     REGEX "^#define LTMC_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*LTMC_VERSION_${part} ([0-9]+).*" "\\1" LTMC_VERSION_${part} "${LTMC_VERSION_LINES}")
endforeach()
project(ltmc VERSION ${LTMC_VERSION_MAJOR}.${LTMC_VERSION_MINOR}.${LTMC_VERSION_PATCH} LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
# The layers also go into the shared decoder library.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LTMC_BUILD_TESTS "Build the Catch2 test suite" ON)
option(LTMC_FUZZ_LIBFUZZER "Build the fuzz targets with clang's libFuzzer (otherwise as corpus replayers)" OFF)
option(LTMC_DECODER_ONLY "Build only the decoder library (libltmc) for players: no encoder, apps or tests" OFF)
option(LTMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(LTMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)  # false alarms under ASan at -O2
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

# Dependencies: Debian packages only (see README).
if(EMSCRIPTEN)
  # The web decoder (apps/web/build.sh): Draco's decoder and zstd's decompressor built for
  # WebAssembly from Debian's source packages by apps/web/build-deps.sh into LTMC_WEB_DEPS.
  set(LTMC_WEB_DEPS "" CACHE PATH "Prefix with Draco and zstd built for WebAssembly (apps/web/build-deps.sh)")
  if(NOT LTMC_DECODER_ONLY OR NOT LTMC_SOLVER STREQUAL "eigen" OR NOT EXISTS "${LTMC_WEB_DEPS}/lib/libdraco.a")
    message(FATAL_ERROR "the WebAssembly build needs -DLTMC_DECODER_ONLY=ON -DLTMC_SOLVER=eigen -DLTMC_WEB_DEPS=PREFIX")
  endif()
  add_library(draco::draco STATIC IMPORTED GLOBAL)
  set_target_properties(draco::draco PROPERTIES IMPORTED_LOCATION ${LTMC_WEB_DEPS}/lib/libdraco.a
                                                INTERFACE_INCLUDE_DIRECTORIES ${LTMC_WEB_DEPS}/include)
  add_library(zstd::libzstd_shared STATIC IMPORTED GLOBAL)  # the name the native build links
  set_target_properties(zstd::libzstd_shared PROPERTIES IMPORTED_LOCATION ${LTMC_WEB_DEPS}/lib/libzstd.a
                                                        INTERFACE_INCLUDE_DIRECTORIES ${LTMC_WEB_DEPS}/include)
else()
  find_package(zstd CONFIG REQUIRED)
  find_package(draco CONFIG REQUIRED)
endif()
find_package(Eigen3 CONFIG REQUIRED)
find_package(Threads REQUIRED)
if(NOT LTMC_DECODER_ONLY)
  find_package(CLI11 CONFIG REQUIRED)
endif()
set(LTMC_SOLVER cholmod CACHE STRING "Sparse Cholesky backend of the decoder: cholmod or eigen")
set_property(CACHE LTMC_SOLVER PROPERTY STRINGS cholmod eigen)
if(LTMC_SOLVER STREQUAL "cholmod")
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  set(LTMC_SOLVER_LIBRARIES ${CHOLMOD_LIBRARY})
elseif(LTMC_SOLVER STREQUAL "eigen")
  set(LTMC_SOLVER_LIBRARIES "")
else()
  message(FATAL_ERROR "LTMC_SOLVER must be cholmod or eigen, not ${LTMC_SOLVER}")
endif()

add_subdirectory(bitstream)
add_subdirectory(format)
add_subdirectory(codec)
if(EMSCRIPTEN)
  add_subdirectory(apps/web)
endif()
if(LTMC_DECODER_ONLY)
  return()
endif()
add_subdirectory(apps)

if(LTMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
