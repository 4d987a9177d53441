# The codec layer, in the folders that show its architecture: common/ (what both sides use),
# decoder/ (the sequence decoder and libltmc, the C API players embed) and encoder/. Includes go
# common <- decoder, common <- encoder, never between decoder and encoder. The public headers are
# in include/ltmc/.
add_subdirectory(common)
add_subdirectory(decoder)
# LTMC_DECODER_ONLY builds just common/ and decoder/: no encoder, k-means, principal components,
# Spectra or CLI11, so that players, native and WebAssembly, carry only these.
if(NOT LTMC_DECODER_ONLY)
  add_subdirectory(encoder)
endif()
