/* Decoders in many threads: a player decodes several streams at once, one decoder per thread,
 * and a decoder may take a second thread of its own (ltmc_settings.threads). One thread per file
 * and one more decode the files at once, again and again (so two of them share the first file's
 * bytes in memory), and every frame must equal that of a serial decode done first. The players
 * take topology changes (accept_topology_changes), so that a file of several segments (format 1.8)
 * is decoded too, its decoders dropping the next GOP's preparation at each segment's start. Only
 * the public C API. Built with -DLTMC_SANITIZE=thread, ThreadSanitizer reports any race and fails
 * the run.
 * Usage: test_decoder_threads A.ltmc [B.ltmc ...] (at most 8 files) */
#include <ltmc/ltmc.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { kMaxFiles = 8, kRounds = 6 };

typedef struct {
  const char *path;
  unsigned char *bytes; /* the whole file, shared read-only by the threads that decode it */
  size_t size;
  float *frames;     /* the serial decode: frame after frame, each 3 × its segment's vertex count floats */
  size_t *frame_at;  /* where frame i starts in `frames`; frame_count + 1 entries */
  uint32_t frame_count;
  uint32_t topology_changes; /* the LTMC_NEW_TOPOLOGY statuses of the serial decode */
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

/* The mesh in force: `frame` grown to hold one of its frames, whose float count goes in *floats. */
static int take_mesh(ltmc_decoder *decoder, float **frame, size_t *floats) {
  ltmc_info info;
  if (ltmc_decoder_get_info(decoder, &info) != LTMC_OK) return 0;
  const size_t needed = 3 * (size_t)info.vertex_count;
  if (needed > *floats || !*frame) {
    float *grown = realloc(*frame, (needed > 0 ? needed : 1) * sizeof(float));
    if (!grown) return 0;
    *frame = grown;
  }
  *floats = needed;
  return 1;
}

/* The next frame as a player of segments takes it: at LTMC_NEW_TOPOLOGY, the new mesh, then the
 * frame. LTMC_OK, LTMC_END or an error. */
static int next_frame(ltmc_decoder *decoder, float **frame, size_t *floats, uint32_t *topology_changes) {
  int status;
  while ((status = ltmc_decoder_next_frame(decoder, *frame, *floats)) == LTMC_NEW_TOPOLOGY) {
    ++*topology_changes;
    if (!take_mesh(decoder, frame, floats)) return LTMC_ERROR_OUT_OF_MEMORY;
  }
  return status;
}

/* Decodes every frame of an open decoder and compares each with the serial decode `expected`, or
 * (expected NULL) records them as `record`'s serial decode; returns the frame count, or -1 with a
 * message in `why`. */
static long decode_all(ltmc_decoder *decoder, const SerialDecode *expected, SerialDecode *record, char *why,
                       size_t why_size) {
  const SerialDecode *f = expected;
  float *frame = NULL;
  size_t floats = 0;
  uint32_t changes = 0;
  long count = 0;
  int status = take_mesh(decoder, &frame, &floats) ? LTMC_OK : LTMC_ERROR_OUT_OF_MEMORY;
  while (status == LTMC_OK && (status = next_frame(decoder, &frame, &floats, &changes)) == LTMC_OK) {
    if (expected) {
      if ((uint32_t)count >= f->frame_count || f->frame_at[count + 1] - f->frame_at[count] != floats ||
          memcmp(frame, f->frames + f->frame_at[count], floats * sizeof(float)) != 0) {
        snprintf(why, why_size, "frame %ld differs from the serial decode", count);
        free(frame);
        return -1;
      }
    } else {
      const size_t end = (count ? record->frame_at[count] : 0) + floats;
      float *grown = realloc(record->frames, end * sizeof(float));
      size_t *grown_at = realloc(record->frame_at, (size_t)(count + 2) * sizeof(size_t));
      if (grown) record->frames = grown;
      if (grown_at) record->frame_at = grown_at;
      if (!grown || !grown_at) {
        status = LTMC_ERROR_OUT_OF_MEMORY;
        break;
      }
      if (count == 0) record->frame_at[0] = 0;
      record->frame_at[count + 1] = end;
      memcpy(record->frames + record->frame_at[count], frame, floats * sizeof(float));
    }
    ++count;
  }
  free(frame);
  if (status != LTMC_END) {
    snprintf(why, why_size, "frame %ld: %s", count,
             status == LTMC_ERROR_OUT_OF_MEMORY ? "out of memory" : ltmc_decoder_error_message(decoder));
    return -1;
  }
  if (!expected) {
    record->topology_changes = changes;
  } else if (changes != f->topology_changes) {
    snprintf(why, why_size, "%u topology changes, not %u as in the serial decode", changes, f->topology_changes);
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
    settings.accept_topology_changes = 1;
    int status = round % 2 ? ltmc_decoder_open_file_with(f->path, &settings, &decoder)
                           : ltmc_decoder_open_memory_with(f->bytes, f->size, &settings, &decoder);
    char why[400] = "";
    if (status != LTMC_OK) {
      snprintf(why, sizeof why, "open: %s", ltmc_decoder_error_message(decoder));
    } else if (round % 3 == 2 && f->frame_count > 1) {
      const uint32_t middle = f->frame_count / 2;
      float *frame = NULL;
      size_t floats = 0;
      uint32_t changes = 0;
      if (ltmc_decoder_seek(decoder, middle) != LTMC_OK || !take_mesh(decoder, &frame, &floats) ||
          next_frame(decoder, &frame, &floats, &changes) != LTMC_OK ||
          f->frame_at[middle + 1] - f->frame_at[middle] != floats ||
          memcmp(frame, f->frames + f->frame_at[middle], floats * sizeof(float)) != 0)
        snprintf(why, sizeof why, "after a seek, frame %u differs from the serial decode", middle);
      free(frame);
    } else if (decode_all(decoder, f, NULL, why, sizeof why) != (long)f->frame_count && !why[0]) {
      snprintf(why, sizeof why, "not %u frames", f->frame_count);
    }
    if (why[0]) snprintf(job->failure, sizeof job->failure, "thread %d, %s, round %d: %s", job->index, f->path, round, why);
    ltmc_decoder_close(decoder);
  }
  return NULL;
}

int main(int argc, char **argv) {
  const int file_count = argc - 1, thread_count = file_count + 1;
  if (file_count < 1 || file_count > kMaxFiles) {
    fprintf(stderr, "usage: test_decoder_threads A.ltmc [B.ltmc ...] (at most %d files)\n", kMaxFiles);
    return 2;
  }
  SerialDecode files[kMaxFiles];
  memset(files, 0, sizeof files);
  for (int i = 0; i < file_count; ++i) {
    SerialDecode *f = &files[i];
    f->path = argv[1 + i];
    if (!read_whole_file(f)) {
      fprintf(stderr, "test_decoder_threads: %s: cannot read\n", f->path);
      return 1;
    }
    ltmc_decoder *decoder = NULL;
    ltmc_settings settings;
    ltmc_default_settings(&settings);
    settings.accept_topology_changes = 1;
    char why[400] = "";
    long count = -1;
    if (ltmc_decoder_open_memory_with(f->bytes, f->size, &settings, &decoder) == LTMC_OK)
      count = decode_all(decoder, NULL, f, why, sizeof why);
    else
      snprintf(why, sizeof why, "%s", ltmc_decoder_error_message(decoder));
    ltmc_decoder_close(decoder);
    if (count <= 0) {
      fprintf(stderr, "test_decoder_threads: %s: the serial decode failed: %s\n", f->path, why);
      return 1;
    }
    f->frame_count = (uint32_t)count;
  }

  pthread_t threads[kMaxFiles + 1];
  ThreadJob jobs[kMaxFiles + 1];
  for (int t = 0; t < thread_count; ++t) {
    jobs[t].file = &files[t % file_count]; /* the last thread decodes file 0 beside thread 0 */
    jobs[t].index = t;
    jobs[t].failure[0] = '\0';
    if (pthread_create(&threads[t], NULL, decode_in_thread, &jobs[t]) != 0) {
      fprintf(stderr, "test_decoder_threads: cannot start thread %d\n", t);
      return 1;
    }
  }
  int failed = 0;
  for (int t = 0; t < thread_count; ++t) {
    pthread_join(threads[t], NULL);
    if (jobs[t].failure[0]) {
      fprintf(stderr, "test_decoder_threads: %s\n", jobs[t].failure);
      failed = 1;
    }
  }
  for (int i = 0; i < file_count; ++i) {
    if (!failed)
      printf("ok   %s: %u frames (topology changes: %u), decoded in %d threads at once %d times each, as decoded "
             "serially\n",
             files[i].path, files[i].frame_count, files[i].topology_changes, thread_count, kRounds);
    free(files[i].bytes);
    free(files[i].frames);
    free(files[i].frame_at);
  }
  return failed;
}
