# The WebAssembly decoder: libltmc's C API as an ES module (ltmc_wasm.js + ltmc_wasm.wasm), which
# src/ltmc.js wraps. Built by apps/web/build.sh with Debian's Emscripten.
add_executable(ltmc_wasm ltmc_wasm.c)
target_link_libraries(ltmc_wasm PRIVATE ltmc_static)
set(LTMC_WASM_EXPORTS
    _ltmc_version _ltmc_default_settings _ltmc_decoder_open_memory_with _ltmc_decoder_open_push _ltmc_decoder_push
    _ltmc_decoder_push_end _ltmc_decoder_get_info _ltmc_decoder_get_faces _ltmc_decoder_get_uvs
    _ltmc_decoder_get_uv_indices _ltmc_decoder_next_frame _ltmc_decoder_seek
    _ltmc_decoder_error_message _ltmc_decoder_close _ltmc_vertex_normals _ltmc_status_string _malloc _free)
string(REPLACE ";" "," LTMC_WASM_EXPORT_LIST "${LTMC_WASM_EXPORTS}")
target_link_options(ltmc_wasm PRIVATE
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createLtmcWasm -sENVIRONMENT=web,worker
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB -sFILESYSTEM=0
  "-sEXPORTED_FUNCTIONS=${LTMC_WASM_EXPORT_LIST}" "-sEXPORTED_RUNTIME_METHODS=UTF8ToString")
