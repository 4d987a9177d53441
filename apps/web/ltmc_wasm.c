/* The WebAssembly module's link unit. Its functions are libltmc's C API (ltmc/ltmc.h), exported as
 * listed in CMakeLists.txt; src/ltmc.js is the JavaScript interface over them. Nothing web-specific
 * lives in C: the decoder is the same code as the native library's. */
#include <ltmc/ltmc.h>
