/* ltmc-play FILE [--raw] [--loops N] [--seek F] [--threads N] [--max-memory MIB] [--pace]: the
 * example player. It uses only the installed C API (<ltmc/ltmc.h>): decodes every frame (from
 * frame F with --seek, after reporting how long the seek took), optionally writes them to stdout
 * as float32 x y z (the same bytes as `ltmc-dec --stream`), and reports the decoding rate on
 * stderr. --threads gives the decoder threads (ltmc_settings.threads), --max-memory its memory
 * limit (max_memory_bytes, in MiB; 0 for the default). --pace plays at the file's frame rate, as
 * a player shows frames: frame i is due 1/fps after frame i-1 was due, the player waits for it
 * when it is early, and it reports the frames that came after their time and by how much (a late
 * frame holds the one before it on screen, and the frames after it are due from when it came).
 * A file whose topology changes (format 1.8 segments) plays too: the player opts in
 * (accept_topology_changes), and at each LTMC_NEW_TOPOLOGY takes the new mesh's counts and faces
 * and grows its buffer; --raw then writes each frame with its own vertex count (the bytes of
 * `ltmc-dec --stream --segments`). */
#define _POSIX_C_SOURCE 200112L /* clock_gettime, nanosleep and getrusage under -std=c99 */
#include <ltmc/ltmc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

static double seconds_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* LTMC_NEW_TOPOLOGY: the next frame is of another mesh. Its counts into *info, its faces into
 * *faces, each buffer grown to fit; LTMC_OK, or a negative status. */
static int take_new_mesh(ltmc_decoder *decoder, ltmc_info *info, float **xyz, size_t *capacity, uint32_t **faces,
                         size_t *face_capacity) {
  int status = ltmc_decoder_get_info(decoder, info);
  if (status != LTMC_OK) return status;
  if (3 * (size_t)info->vertex_count > *capacity) {
    float *grown = realloc(*xyz, sizeof(float) * 3 * (size_t)info->vertex_count);
    if (!grown) return LTMC_ERROR_OUT_OF_MEMORY;
    *xyz = grown, *capacity = 3 * (size_t)info->vertex_count;
  }
  if (3 * (size_t)info->face_count > *face_capacity) {
    uint32_t *grown = realloc(*faces, sizeof(uint32_t) * 3 * (size_t)info->face_count);
    if (!grown) return LTMC_ERROR_OUT_OF_MEMORY;
    *faces = grown, *face_capacity = 3 * (size_t)info->face_count;
  }
  return ltmc_decoder_get_faces(decoder, *faces, *face_capacity);
}

int main(int argc, char **argv) {
  const char *path = NULL;
  int raw = 0;
  long loops = 1;
  long seek_to = -1;
  long threads = 0, max_memory_mib = 0;
  int pace = 0;
  const char *usage_line =
      "usage: ltmc-play FILE [--raw] [--loops N] [--seek F] [--threads N] [--max-memory MIB] [--pace]\n";
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--raw") == 0) {
      raw = 1;
    } else if (strcmp(argv[i], "--loops") == 0 && i + 1 < argc) {
      loops = strtol(argv[++i], NULL, 10);
    } else if (strcmp(argv[i], "--seek") == 0 && i + 1 < argc) {
      seek_to = strtol(argv[++i], NULL, 10);
    } else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = strtol(argv[++i], NULL, 10);
    } else if (strcmp(argv[i], "--max-memory") == 0 && i + 1 < argc) {
      max_memory_mib = strtol(argv[++i], NULL, 10);
    } else if (strcmp(argv[i], "--pace") == 0) {
      pace = 1;
    } else if (!path && argv[i][0] != '-') {
      path = argv[i];
    } else {
      fputs(usage_line, stderr);
      return 2;
    }
  }
  if (!path || loops < 1 || seek_to < -1 || threads < 0 || threads > (long)LTMC_MAX_THREADS || max_memory_mib < 0 ||
      max_memory_mib > (1L << 30)) {
    fputs(usage_line, stderr);
    return 2;
  }
  ltmc_settings settings;
  ltmc_default_settings(&settings);
  settings.threads = (uint32_t)threads;
  settings.accept_topology_changes = 1;
  if (max_memory_mib > 0) settings.max_memory_bytes = (uint64_t)max_memory_mib << 20;
  ltmc_decoder *decoder = NULL;
  const double open_start = seconds_now();
  int status = ltmc_decoder_open_file_with(path, &settings, &decoder);
  ltmc_info info;
  if (status == LTMC_OK) status = ltmc_decoder_get_info(decoder, &info);
  if (status != LTMC_OK) {
    fprintf(stderr, "ltmc-play: %s: %s: %s\n", path, ltmc_status_string(status), ltmc_decoder_error_message(decoder));
    ltmc_decoder_close(decoder);
    return 1;
  }
  /* The mesh in force: a renderer would upload its faces once, and again at each new topology. */
  size_t capacity = 3 * (size_t)info.vertex_count, face_capacity = 3 * (size_t)info.face_count;
  float *xyz = malloc(sizeof(float) * capacity);
  uint32_t *faces = malloc(sizeof(uint32_t) * face_capacity);
  if (!xyz || !faces) {
    fprintf(stderr, "ltmc-play: out of memory\n");
    free(xyz);
    free(faces);
    ltmc_decoder_close(decoder);
    return 1;
  }
  status = ltmc_decoder_get_faces(decoder, faces, face_capacity);
  uint32_t fewest_vertices = info.vertex_count, most_vertices = info.vertex_count;
  if (seek_to >= 0 && status == LTMC_OK) {
    const double seek_start = seconds_now();
    status = ltmc_decoder_seek(decoder, (uint32_t)seek_to);
    if (status == LTMC_OK) fprintf(stderr, "seek to frame %ld: %.3f ms\n", seek_to, 1e3 * (seconds_now() - seek_start));
  }
  unsigned long frames = 0;
  double start = seconds_now();
  /* --pace: when frame 0 came, and the frames that came after their time. */
  double first_frame_at = 0, worst_late = 0, total_late = 0;
  unsigned long late_frames = 0, worst_frame = 0;
  const double frame_time = info.fps > 0 ? 1.0 / info.fps : 0;
  for (long loop = 0; loop < loops && status >= 0; ++loop) {
    if (loop > 0) status = ltmc_decoder_seek(decoder, 0);
    while (status >= 0 && (status = ltmc_decoder_next_frame(decoder, xyz, capacity)) >= 0 && status != LTMC_END) {
      if (status == LTMC_NEW_TOPOLOGY) {
        status = take_new_mesh(decoder, &info, &xyz, &capacity, &faces, &face_capacity);
        if (status == LTMC_OK && info.vertex_count < fewest_vertices) fewest_vertices = info.vertex_count;
        if (status == LTMC_OK && info.vertex_count > most_vertices) most_vertices = info.vertex_count;
        continue;
      }
      if (pace) {
        const double now = seconds_now();
        if (frames == 0) {
          first_frame_at = now;
          fprintf(stderr, "first frame %.1f ms after open\n", 1e3 * (now - open_start));
        }
        const double due = first_frame_at + (double)frames * frame_time;
        if (now > due) {
          const double late = now - due;
          ++late_frames;
          total_late += late;
          if (late > worst_late) worst_late = late, worst_frame = frames;
          fprintf(stderr, "frame %lu late by %.1f ms\n", frames, 1e3 * late);
          /* The player held the frame before it while it waited: the frames after it are due
           * from when it came, so that one stall counts once. */
          first_frame_at += late;
        } else if (due > now) {
          struct timespec wait = {(time_t)(due - now), (long)(1e9 * ((due - now) - (double)(time_t)(due - now)))};
          nanosleep(&wait, NULL);
        }
      }
      ++frames;
      /* float32 little-endian on the hosts LTMC supports (x86-64, arm64). */
      if (raw && fwrite(xyz, sizeof(float) * 3, info.vertex_count, stdout) != info.vertex_count) {
        fprintf(stderr, "ltmc-play: stdout: write error\n");
        status = LTMC_ERROR_IO;
      }
    }
    if (status == LTMC_END) status = LTMC_OK;
  }
  double elapsed = seconds_now() - start;
  char vertices[64];
  if (fewest_vertices == most_vertices)
    snprintf(vertices, sizeof vertices, "%u vertices", most_vertices);
  else
    snprintf(vertices, sizeof vertices, "%u to %u vertices", fewest_vertices, most_vertices);
  if (status < 0) {
    fprintf(stderr, "ltmc-play: %s: %s: %s\n", path, ltmc_status_string(status), ltmc_decoder_error_message(decoder));
  } else {
    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage); /* ru_maxrss: peak resident set, in KiB on Linux */
    fprintf(stderr,
            "%lu frames of %s in %.3f s: %.1f frames per second (the file plays at %g); peak memory %.1f MiB\n",
            frames, vertices, elapsed, elapsed > 0 ? (double)frames / elapsed : 0.0, info.fps,
            (double)usage.ru_maxrss / 1024.0);
    if (pace)
      fprintf(stderr, "paced at %g fps: %lu of %lu frames late, %.1f ms late in all, the worst frame %lu by %.1f ms\n",
              info.fps, late_frames, frames, 1e3 * total_late, worst_frame, 1e3 * worst_late);
  }
  free(xyz);
  free(faces);
  ltmc_decoder_close(decoder);
  return status < 0 ? 1 : 0;
}
