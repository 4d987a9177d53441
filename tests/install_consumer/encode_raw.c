/* A tool outside LTMC that embeds the installed encoder library (ltmc/ltmc_encoder.h): raw float32
 * x y z frames from stdin, the faces from a file of uint32 triples, the .ltmc to OUT.
 * usage: encode_raw VERTEX_COUNT FACES.u32 OUT.ltmc [GOP] */
#include <stdio.h>
#include <stdlib.h>

#include "ltmc/ltmc_encoder.h"

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: encode_raw VERTEX_COUNT FACES.u32 OUT.ltmc [GOP]\n");
    return 2;
  }
  const uint32_t vertex_count = (uint32_t)strtoul(argv[1], NULL, 10);
  FILE *face_file = fopen(argv[2], "rb");
  if (!face_file) return fprintf(stderr, "encode_raw: %s: cannot open\n", argv[2]), 1;
  size_t capacity = 3 << 16, count = 0;
  uint32_t *faces = malloc(capacity * sizeof *faces);
  size_t n;
  while (faces && (n = fread(faces + count, sizeof *faces, capacity - count, face_file)) > 0) {
    count += n;
    if (count == capacity) faces = realloc(faces, (capacity *= 2) * sizeof *faces);
  }
  fclose(face_file);
  ltmc_encoder_settings settings;
  ltmc_encoder_default_settings(&settings);
  if (argc > 4) settings.gop_length = (uint32_t)strtoul(argv[4], NULL, 10);
  ltmc_encoder *encoder = NULL;
  int status = ltmc_encoder_open_file(argv[3], vertex_count, faces, count / 3, &settings, &encoder);
  float *xyz = malloc(3 * (size_t)vertex_count * sizeof *xyz);
  while (status == LTMC_OK && fread(xyz, sizeof *xyz, 3 * (size_t)vertex_count, stdin) == 3 * (size_t)vertex_count)
    status = ltmc_encoder_push_frame(encoder, xyz, 3 * (size_t)vertex_count);
  if (status == LTMC_OK) status = ltmc_encoder_finish(encoder);
  if (status != LTMC_OK) fprintf(stderr, "encode_raw: %s\n", ltmc_encoder_error_message(encoder));
  ltmc_encoder_close(encoder);
  free(xyz);
  free(faces);
  return status == LTMC_OK ? 0 : 1;
}
