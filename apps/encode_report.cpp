#include "encode_report.h"

#include <cstdio>

namespace ltmc::app {
namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string parts_json(const PartSizes& p) {
  return "{\"key_frames\": " + std::to_string(p.key_frames) + ", \"connectivity\": " + std::to_string(p.connectivity) +
         ", \"labels\": " + std::to_string(p.labels) + ", \"matrices\": " + std::to_string(p.matrices) +
         ", \"anchors\": " + std::to_string(p.anchors) + ", \"modes\": " + std::to_string(p.modes) +
         ", \"container\": " + std::to_string(p.container) +
         (p.texture_coordinates > 0 ? ", \"uvs\": " + std::to_string(p.texture_coordinates) : std::string()) +
         ", \"total\": " + std::to_string(p.total()) + "}";
}

}  // namespace

std::string encode_report_json(const EncodeReportInput& r) {
  const EncoderOptions& o = r.options;
  const double vertex_frames = double(r.vertex_count) * r.frame_count;
  std::string j = "{\n";
  j += "  \"input\": " + json_string(r.input) + ",\n  \"output\": " + json_string(r.output) + ",\n";
  j += "  \"vertices\": " + std::to_string(r.vertex_count) + ", \"faces\": " + std::to_string(r.face_count) +
       ", \"frames\": " + std::to_string(r.frame_count) + ",\n";
  j += "  \"options\": {\"gop\": " + std::to_string(o.gop_length) + ", \"clusters\": " + std::to_string(o.clusters) +
       ", \"key_qp\": " + std::to_string(ltmc::key_frame_qp_of(o)) + ", \"anchors\": " + std::to_string(o.extra_anchors) +
       ", \"matrix_bits\": " + std::to_string(o.matrix_step_log2) + ", \"labels\": " +
       (o.labels_per_gop ? "\"gop\"" : "\"frame\"") + ", \"threads\": " + std::to_string(o.threads) + "},\n";
  j += "  \"bytes\": " + parts_json(r.sizes) + ",\n";
  j += "  \"bpvf\": " + number(8.0 * double(r.sizes.total()) / vertex_frames) + ",\n";
  j += "  \"encode_seconds\": " + number(r.encode_seconds) + ",\n";
  const ErrorSummary& e = r.errors;
  j += "  \"kg_percent\": " + number(e.kg_percent) + ", \"eq12_mean\": " + number(e.eq12_mean) +
       ", \"eq12_max\": " + number(e.eq12_max) + ", \"max_vertex_error\": " + number(e.max_vertex_error) +
       ", \"normal_error_deg\": " + number(e.normal_error_deg) + ",\n";
  j += "  \"per_gop\": [\n";
  for (size_t i = 0; i < r.gops.size(); ++i) {
    const GopRecord& g = r.gops[i];
    const ErrorSummary& ge = g.errors;
    j += "    {\"first_frame\": " + std::to_string(g.first_frame) + ", \"frames\": " + std::to_string(g.frames) +
         ", \"clusters\": " + std::to_string(g.max_clusters) + ", \"key_qp\": " + std::to_string(g.key_frame_qp) +
         ", \"matrix_bits\": " + std::to_string(g.matrix_step_log2) +
         ", \"modes\": " + std::to_string(g.residual_modes) +
         ", \"mode_bits\": " + std::to_string(g.mode_coefficient_step_log2) +
         ", \"mode_value_bits\": " + std::to_string(g.mode_value_step_log2) + ", \"bytes\": " + parts_json(g.bytes) +
         ", \"bpvf\": " + number(8.0 * double(g.bytes.total()) / (double(r.vertex_count) * g.frames)) +
         ", \"kg_percent\": " + number(ge.kg_percent) + ", \"eq12_mean\": " + number(ge.eq12_mean) +
         ", \"max_vertex_error\": " + number(ge.max_vertex_error) +
         ", \"normal_error_deg\": " + number(ge.normal_error_deg);
    j += i + 1 < r.gops.size() ? "},\n" : "}\n";
  }
  j += "  ],\n";
  j += "  \"per_frame\": [\n";
  for (size_t i = 0; i < r.frames.size(); ++i) {
    const FrameRecord& f = r.frames[i];
    j += "    {\"frame\": " + std::to_string(f.frame) + ", \"key_frame\": " + (f.key_frame ? "true" : "false") +
         ", \"clusters\": " + std::to_string(f.clusters) + ", \"bytes\": " + parts_json(f.bytes);
    if (f.frame < e.eq12_per_frame.size())
      j += ", \"eq12\": " + number(e.eq12_per_frame[f.frame]) +
           ", \"max_vertex_error\": " + number(e.max_vertex_error_per_frame[f.frame]) +
           ", \"normal_error_deg\": " + number(e.normal_error_per_frame[f.frame]);
    j += i + 1 < r.frames.size() ? "},\n" : "}\n";
  }
  j += "  ]\n}\n";
  return j;
}

}  // namespace ltmc::app
