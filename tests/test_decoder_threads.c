/* Decoders in many threads: a player decodes several streams at once, one decoder per thread,
 * and a decoder may take a second thread of its own (ltmc_settings.threads). Four threads decode
 * three files at once, again and again (so two of them share one file's bytes in memory), and
 * every frame must equal that of a serial decode done first. Only the public C API. Built with
 * -DLTMC_SANITIZE=thread, ThreadSanitizer reports any race and fails the run.
 * Usage: test_decoder_threads A.ltmc B.ltmc C.ltmc */
#include <ltmc/ltmc.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { kFiles = 3, kThreads = 4, kRounds = 6 };

typedef struct {
  const char *path;
  unsigned char *bytes; /* the whole file, shared read-only by the threads that decode it */
  size_t size;
  float *frames; /* the serial decode: frame_count × 3 × vertex_count floats */
  uint32_t frame_count, vertex_count;
} SerialDecode;

typedef struct {
  const SerialDecode *file;
  int index;
  char failure[512]; /* empty when every frame matched */
} ThreadJob;

static int read_whole_file(SerialDecode *f) {
  FILE *in = fopen(f->path, "rb");
  if (!in) return 0;
  fseek(in, 0, SEEK_END);
  long size = ftell(in);
  fseek(in, 0, SEEK_SET);
  f->bytes = malloc(size > 0 ? (size_t)size : 1);
  f->size = size > 0 ? (size_t)size : 0;
  int ok = f->bytes && size > 0 && fread(f->bytes, 1, f->size, in) == f->size;
  fclose(in);
  return ok;
}

/* Decodes every frame of an open decoder into `frames` (or compares with it when `expected` is
 * set); returns the frame count, or -1 with a message in `why`. */
static long decode_all(ltmc_decoder *decoder, uint32_t vertex_count, const float *expected, float **frames,
                       char *why, size_t why_size) {
  const size_t floats = 3 * (size_t)vertex_count;
  float *frame = malloc(floats * sizeof(float));
  long count = 0;
  int status;
  while (frame && (status = ltmc_decoder_next_frame(decoder, frame, floats)) == LTMC_OK) {
    if (expected) {
      if (memcmp(frame, expected + (size_t)count * floats, floats * sizeof(float)) != 0) {
        snprintf(why, why_size, "frame %ld differs from the serial decode", count);
        free(frame);
        return -1;
      }
    } else {
      float *grown = realloc(*frames, (size_t)(count + 1) * floats * sizeof(float));
      if (!grown) break;
      *frames = grown;
      memcpy(grown + (size_t)count * floats, frame, floats * sizeof(float));
    }
    ++count;
  }
  free(frame);
  if (!frame || status != LTMC_END) {
    snprintf(why, why_size, "frame %ld: %s", count, frame ? ltmc_decoder_error_message(decoder) : "out of memory");
    return -1;
  }
  return count;
}

static void *decode_in_thread(void *argument) {
  ThreadJob *job = argument;
  const SerialDecode *f = job->file;
  for (int round = 0; round < kRounds && !job->failure[0]; ++round) {
    ltmc_decoder *decoder = NULL;
    /* half of the rounds from the shared buffer, half from the file; one in three also seeks;
     * rounds 2, 3 (and 6, 7...) give the decoder a second thread, which prepares each next GOP */
    ltmc_settings settings;
    ltmc_default_settings(&settings);
    settings.threads = round % 4 >= 2 ? 2 : 0;
    int status = round % 2 ? ltmc_decoder_open_file_with(f->path, &settings, &decoder)
                           : ltmc_decoder_open_memory_with(f->bytes, f->size, &settings, &decoder);
    char why[400] = "";
    if (status != LTMC_OK) {
      snprintf(why, sizeof why, "open: %s", ltmc_decoder_error_message(decoder));
    } else if (round % 3 == 2 && f->frame_count > 1) {
      const uint32_t middle = f->frame_count / 2;
      const size_t floats = 3 * (size_t)f->vertex_count;
      float *frame = malloc(floats * sizeof(float));
      if (ltmc_decoder_seek(decoder, middle) != LTMC_OK || !frame ||
          ltmc_decoder_next_frame(decoder, frame, floats) != LTMC_OK ||
          memcmp(frame, f->frames + middle * floats, floats * sizeof(float)) != 0)
        snprintf(why, sizeof why, "after a seek, frame %u differs from the serial decode", middle);
      free(frame);
    } else if (decode_all(decoder, f->vertex_count, f->frames, NULL, why, sizeof why) != (long)f->frame_count &&
               !why[0]) {
      snprintf(why, sizeof why, "not %u frames", f->frame_count);
    }
    if (why[0]) snprintf(job->failure, sizeof job->failure, "thread %d, %s, round %d: %s", job->index, f->path, round, why);
    ltmc_decoder_close(decoder);
  }
  return NULL;
}

int main(int argc, char **argv) {
  if (argc != 1 + kFiles) {
    fprintf(stderr, "usage: test_decoder_threads A.ltmc B.ltmc C.ltmc\n");
    return 2;
  }
  SerialDecode files[kFiles];
  memset(files, 0, sizeof files);
  for (int i = 0; i < kFiles; ++i) {
    SerialDecode *f = &files[i];
    f->path = argv[1 + i];
    if (!read_whole_file(f)) {
      fprintf(stderr, "test_decoder_threads: %s: cannot read\n", f->path);
      return 1;
    }
    ltmc_decoder *decoder = NULL;
    ltmc_info info;
    char why[400] = "";
    long count = -1;
    if (ltmc_decoder_open_memory(f->bytes, f->size, &decoder) == LTMC_OK &&
        ltmc_decoder_get_info(decoder, &info) == LTMC_OK) {
      f->vertex_count = info.vertex_count;
      count = decode_all(decoder, info.vertex_count, NULL, &f->frames, why, sizeof why);
    } else {
      snprintf(why, sizeof why, "%s", ltmc_decoder_error_message(decoder));
    }
    ltmc_decoder_close(decoder);
    if (count <= 0) {
      fprintf(stderr, "test_decoder_threads: %s: the serial decode failed: %s\n", f->path, why);
      return 1;
    }
    f->frame_count = (uint32_t)count;
  }

  pthread_t threads[kThreads];
  ThreadJob jobs[kThreads];
  for (int t = 0; t < kThreads; ++t) {
    jobs[t].file = &files[t % kFiles];  /* thread 3 decodes file 0 beside thread 0 */
    jobs[t].index = t;
    jobs[t].failure[0] = '\0';
    if (pthread_create(&threads[t], NULL, decode_in_thread, &jobs[t]) != 0) {
      fprintf(stderr, "test_decoder_threads: cannot start thread %d\n", t);
      return 1;
    }
  }
  int failed = 0;
  for (int t = 0; t < kThreads; ++t) {
    pthread_join(threads[t], NULL);
    if (jobs[t].failure[0]) {
      fprintf(stderr, "test_decoder_threads: %s\n", jobs[t].failure);
      failed = 1;
    }
  }
  for (int i = 0; i < kFiles; ++i) {
    if (!failed)
      printf("ok   %s: %u frames of %u vertices, decoded in %d threads at once %d times each, as decoded serially\n",
             files[i].path, files[i].frame_count, files[i].vertex_count, kThreads, kRounds);
    free(files[i].bytes);
    free(files[i].frames);
  }
  return failed;
}
