#include "bench_report.h"

#include <cmath>

namespace ltmc::bench {
namespace {

std::string number(double v, const char* format = "%.9g") {
  if (!std::isfinite(v)) return "null";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string cell(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", c);
      q += escape;
      continue;
    }
    q += c;
  }
  return q + "\"";
}

double figure(const MethodResult& m, const std::string& name) {
  for (const auto& [key, value] : m.figures)
    if (key == name) return value;
  return NAN;
}

}  // namespace

void print_table(const BenchRun& run, std::FILE* out) {
  const BenchSequence& s = *run.sequence;
  std::fprintf(out, "%s: %u frames, %u vertices, %zu faces; medians of %d encode and %d decode runs\n\n",
               s.input.c_str(), s.frame_count(), s.vertex_count, s.faces.size() / 3, run.encode_runs, run.decode_runs);
  std::fprintf(out, "%-26s %9s %9s %9s %9s %10s %9s %9s %9s\n", "method", "bpvf", "KG %", "Eq.12", "normal", "max vert",
               "enc f/s", "dec f/s", "dec MiB");
  bool accounted = false;
  for (const MethodResult& m : run.methods) {
    std::string rate = cell(m.bpvf, "%.3f") + (m.rate_from_accounting ? "*" : "");
    accounted |= m.rate_from_accounting;
    std::fprintf(out, "%-26s %9s %9s %9s %9s %10s %9s %9s %9s%s\n", m.label.c_str(), rate.c_str(),
                 cell(m.errors.kg_percent, "%.4f").c_str(), cell(m.errors.eq12_mean, "%.4f").c_str(),
                 cell(m.errors.normal_error_deg, "%.3f").c_str(), cell(m.errors.max_vertex_error, "%.3f").c_str(),
                 cell(m.encode_fps, "%.1f").c_str(), cell(m.decode_fps, "%.1f").c_str(),
                 cell(m.decoder_peak_mib, "%.1f").c_str(), m.errors.finite ? "" : "  NON-FINITE");
  }
  std::fprintf(
      out,
      "\nbpvf: whole coded bytes (Draco: the sum of every frame's), 8·bytes/(vertices·frames). Eq. 12 mean and "
      "the largest vertex error in mean edge lengths, normal error in degrees.\n");
  if (accounted)
    std::fprintf(out, "*: the paper's accounting (coefficients × 64 bits), not a file; key frame not counted.\n");
  if (std::isfinite(run.decoder_floor_mib))
    std::fprintf(out,
                 "dec MiB: peak resident set of a process that only decodes (one that decodes nothing: %.1f MiB).\n",
                 run.decoder_floor_mib);
}

void print_paper_parity(const BenchRun& run, std::FILE* out) {
  bool header = false;
  for (const MethodResult& m : run.methods) {
    if (!std::isfinite(figure(m, "paper_eq11_bpvf"))) continue;
    if (!header)
      std::fprintf(out,
                   "\npaper parity: Eq. 11 (3×3 matrices of doubles, fixed-length labels) for the same settings\n");
    header = true;
    std::fprintf(out,
                 "  %s: Eq. 11 %.2f bpvf per intermediate frame (matrices %.2f + labels %.2f), %.2f over the "
                 "sequence with these key frames;\n    this file %.3f bpvf (labels %.3f, matrices %.3f, key frames "
                 "%.3f, anchors %.3f, modes %.3f, connectivity and container %.3f)\n",
                 m.label.c_str(), figure(m, "paper_eq11_bpvf"), figure(m, "paper_eq11_matrices_bpvf"),
                 figure(m, "paper_eq11_labels_bpvf"), figure(m, "paper_eq11_with_key_frames_bpvf"), m.bpvf,
                 figure(m, "labels_bpvf"), figure(m, "matrices_bpvf"), figure(m, "key_frames_bpvf"),
                 figure(m, "anchors_bpvf"), figure(m, "modes_bpvf"),
                 figure(m, "connectivity_bpvf") + figure(m, "container_bpvf"));
  }
}

std::string to_json(const BenchRun& run) {
  const BenchSequence& s = *run.sequence;
  std::string j = "{\n  \"sequence\": {\"input\": " + quoted(s.input) +
                  ", \"frames\": " + std::to_string(s.frame_count()) +
                  ", \"vertices\": " + std::to_string(s.vertex_count) +
                  ", \"faces\": " + std::to_string(s.faces.size() / 3) + "},\n";
  j += "  \"runs\": {\"encode\": " + std::to_string(run.encode_runs) +
       ", \"decode\": " + std::to_string(run.decode_runs) + "},\n";
  j += "  \"decoder_floor_mib\": " + number(run.decoder_floor_mib) + ",\n  \"methods\": {";
  for (size_t i = 0; i < run.methods.size(); ++i) {
    const MethodResult& m = run.methods[i];
    const ErrorSummary& e = m.errors;
    j += i ? ",\n" : "\n";
    j += "    " + quoted(m.key) + ": {\"label\": " + quoted(m.label) + ", \"bytes\": " + std::to_string(m.bytes) +
         ", \"bpvf\": " + number(m.bpvf) +
         ", \"rate\": " + (m.rate_from_accounting ? "\"paper accounting\"" : "\"file\"") +
         ", \"kg_percent\": " + number(e.kg_percent) + ", \"eq12_mean\": " + number(e.eq12_mean) +
         ", \"eq12_max\": " + number(e.eq12_max) + ", \"normal_error_deg\": " + number(e.normal_error_deg) +
         ", \"max_vertex_error\": " + number(e.max_vertex_error) + ", \"finite\": " + (e.finite ? "true" : "false") +
         ", \"encode_fps\": " + number(m.encode_fps) + ", \"decode_fps\": " + number(m.decode_fps) +
         ", \"decoder_peak_mib\": " + number(m.decoder_peak_mib);
    for (const auto& [key, value] : m.figures) j += ", " + quoted(key) + ": " + number(value);
    j += "}";
  }
  j += "\n  }\n}\n";
  return j;
}

}  // namespace ltmc::bench
