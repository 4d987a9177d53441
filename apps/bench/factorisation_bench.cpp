// factorisation_bench: the decoder's reconstruction system of one key frame, factored in each way
// CHOLMOD (and Eigen) offers, to choose the factorisation and the ordering for large meshes
// (issue 33). A measurement tool, not part of the default build (apps/CMakeLists.txt).
//
// usage: factorisation_bench INPUT [REST_OBJ] [--repeats N] [--supernodal-only]
//   INPUT     an OBJ/PLY folder (its first frame is the key frame), or a .pc2/.mdd whose first
//             frame is the key frame, with REST_OBJ for the faces
//   --repeats the factorisation and the solve are timed N times (default 3), the median printed
//   --supernodal-only  only what the BLAS changes: the supernodal rows
#include <cholmod.h>
#include <dlfcn.h>
#include <link.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "codec/common/local_frame.h"
#include "codec/common/reconstruction.h"
#include "codec/common/sparse_cholesky.h"
#include "codec/encoder/anchors.h"
#include "frame_list.h"
#include "mesh_file.h"
#include "point_cache.h"
#include "recording_cholesky.h"
#include "run_timer.h"

namespace ltmc {
namespace {

using bench::FactorRecording;
using bench::median;
using bench::Stopwatch;

struct KeyFrame {
  std::vector<double> positions;
  std::vector<uint32_t> faces;
};

KeyFrame read_key_frame(const std::string& input, const std::string& rest) {
  KeyFrame key;
  if (meshio::is_point_cache_path(input)) {
    if (rest.empty()) throw std::runtime_error(input + ": a point cache needs a rest OBJ for its faces");
    meshio::MeshData mesh = meshio::read_mesh(rest);
    meshio::PointCacheReader cache(input);
    if (cache.info().vertex_count != mesh.vertex_count())
      throw std::runtime_error(input + ": its vertex count differs from " + rest + "'s");
    key.positions = cache.read_frame(0);
    key.faces = std::move(mesh.faces);
  } else {
    meshio::MeshData mesh = meshio::read_mesh(meshio::list_frames(input).front());
    key.positions = std::move(mesh.positions);
    key.faces = std::move(mesh.faces);
  }
  return key;
}

// Which BLAS the process loaded: the file behind libblas.so.3 (the update-alternatives choice),
// and OpenBLAS's own account of its kernel and threads when it is OpenBLAS.
std::string loaded_blas() {
  std::string files;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        const char* name = info->dlpi_name;
        if (name && (std::strstr(name, "blas") || std::strstr(name, "blis"))) {
          char real[PATH_MAX];
          auto& out = *static_cast<std::string*>(data);
          out += std::string(out.empty() ? "" : ", ") + name;
          if (realpath(name, real) && std::strcmp(real, name) != 0) out += std::string(" -> ") + real;
        }
        return 0;
      },
      &files);
  std::string text = files.empty() ? "no BLAS library loaded" : files;
  using NameFunction = char* (*)();
  using CountFunction = int (*)();
  auto corename = reinterpret_cast<NameFunction>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  auto config = reinterpret_cast<NameFunction>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
  auto threads = reinterpret_cast<CountFunction>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (corename && config && threads)
    text += "; OpenBLAS " + std::string(config()) + ", kernel " + corename() + ", " + std::to_string(threads()) +
            " thread(s)";
  else if (dlsym(RTLD_DEFAULT, "bli_info_get_version_str"))
    text += "; BLIS";
  else
    text += "; no OpenBLAS or BLIS symbols (the reference BLAS)";
  const char* coretype = std::getenv("OPENBLAS_CORETYPE");
  text += std::string("; OPENBLAS_CORETYPE=") + (coretype ? coretype : "(unset)");
  return text;
}

struct Row {
  std::string what, ordering, solve_with;
  double lnz = 0, flops = -1, factor_megabytes = 0;
  double analyse_seconds = -1, factor_seconds = 0, solve_seconds = 0, error = -1;
  double first_factor_seconds = 0;  // the first, which also allocates L and faults its pages in, as a decoder's does
  double to_ldlt_seconds = -1;  // a supernodal factor turned into the simplicial LDLᵀ that solve3 reads
};

void print_row(const Row& r) {
  char flops[32] = "-", analyse[32] = "-", error[32] = "-", to_ldlt[32] = "-";
  if (r.to_ldlt_seconds >= 0) std::snprintf(to_ldlt, sizeof to_ldlt, "%.3f", r.to_ldlt_seconds);
  if (r.flops >= 0) std::snprintf(flops, sizeof flops, "%.3g", r.flops);
  if (r.analyse_seconds >= 0) std::snprintf(analyse, sizeof analyse, "%.3f", r.analyse_seconds);
  if (r.error >= 0) std::snprintf(error, sizeof error, "%.1e", r.error);
  std::printf("| %-34s | %-16s | %11.0f | %8.1f | %9s | %9s | %9.3f | %9.3f | %9s | %8.2f | %-23s | %7s |\n", r.what.c_str(),
              r.ordering.c_str(), r.lnz, r.factor_megabytes, flops, analyse, r.first_factor_seconds, r.factor_seconds, to_ldlt,
              1e3 * r.solve_seconds, r.solve_with.c_str(), error);
  std::fflush(stdout);
}

const char* ordering_name(int ordering) {
  switch (ordering) {
    case CHOLMOD_NATURAL: return "natural";
    case CHOLMOD_GIVEN: return "given";
    case CHOLMOD_AMD: return "AMD";
    case CHOLMOD_METIS: return "METIS";
    case CHOLMOD_NESDIS: return "NESDIS";
    case CHOLMOD_COLAMD: return "COLAMD";
    case CHOLMOD_POSTORDERED: return "postordered";
  }
  return "?";
}

// The system's right-hand sides: A times the key frame's free positions, x y z as three columns,
// so that the solve should give those positions back (its error is a check of the factor).
struct Columns {
  std::vector<double> expected, b;  // column-major, n × 3
};

// A header over the captured lower triangle, which CHOLMOD reads where it is (as the codec's
// backend does).
cholmod_sparse cholmod_view(LowerTriangle& a) {
  cholmod_sparse m{};
  m.nrow = m.ncol = a.n;
  m.nzmax = a.row.size();
  m.p = a.column_start.data();
  m.i = a.row.data();
  m.x = a.value.data();
  m.stype = -1;
  m.itype = CHOLMOD_INT;
  m.xtype = CHOLMOD_REAL;
  m.dtype = CHOLMOD_DOUBLE;
  m.sorted = m.packed = true;
  return m;
}

cholmod_dense dense_view(std::vector<double>& values, size_t n) {
  cholmod_dense d{};
  d.nrow = d.d = n;
  d.ncol = 3;
  d.nzmax = values.size();
  d.x = values.data();
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

double relative_error(const double* x, const std::vector<double>& expected) {
  double d = 0, e = 0;
  for (size_t k = 0; k < expected.size(); ++k) d += (x[k] - expected[k]) * (x[k] - expected[k]), e += expected[k] * expected[k];
  return std::sqrt(d / e);
}

// One CHOLMOD configuration: analyse once, factor `repeats` times into the same symbolic factor,
// solve the three columns `repeats` times with reused workspace (cholmod_solve2), as a decoder
// would every frame. Returns the permutation, for Eigen to try. With `given`, the ordering is that
// permutation (CHOLMOD_GIVEN): what a key frame costs when the ordering, which depends on the
// connectivity only, is computed once for the sequence.
std::vector<int> run_cholmod(LowerTriangle& a, const Columns& columns, bool supernodal, int ordering, int repeats,
                             Row& row, std::vector<int> given = {}) {
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;
  c.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  c.final_ll = false;  // simplicial: LDLᵀ, the codec's form; supernodal is LLᵀ whatever this says
  if (!given.empty()) ordering = CHOLMOD_GIVEN;
  if (ordering >= 0) {
    c.nmethods = 1;
    c.method[0].ordering = ordering;
  }
  cholmod_sparse matrix = cholmod_view(a);
  Stopwatch analyse_clock;
  cholmod_factor* l = given.empty() ? cholmod_analyze(&matrix, &c) : cholmod_analyze_p(&matrix, given.data(), nullptr, 0, &c);
  row.analyse_seconds = analyse_clock.seconds();
  if (!l) throw std::runtime_error("cholmod_analyze failed");
  row.ordering = ordering >= 0 ? ordering_name(ordering) : std::string("default: ") + ordering_name(c.method[c.selected].ordering);
  row.lnz = c.lnz;
  row.flops = c.fl;
  std::vector<double> factor_times;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch clock;
    if (!cholmod_factorize(&matrix, l, &c) || c.status != CHOLMOD_OK || l->minor < l->n)
      throw std::runtime_error("cholmod_factorize: not positive definite");
    factor_times.push_back(clock.seconds());
  }
  row.factor_seconds = median(factor_times);
  row.first_factor_seconds = factor_times.front();
  row.what = supernodal ? (l->is_super ? "CHOLMOD supernodal LL^T" : "CHOLMOD supernodal? (simplicial)")
                        : (l->is_ll ? "CHOLMOD simplicial LL^T" : "CHOLMOD simplicial LDL^T");
  // The factor's storage: supernodal holds dense blocks with their explicit zeros (xsize).
  row.factor_megabytes = l->is_super ? (8.0 * l->xsize + 4.0 * l->ssize) / 1e6 : 12.0 * double(c.lnz) / 1e6;
  std::vector<double> b = columns.b;
  cholmod_dense rhs = dense_view(b, a.n);
  cholmod_dense *x = nullptr, *y = nullptr, *e = nullptr;
  std::vector<double> solve_times;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch clock;
    if (!cholmod_solve2(CHOLMOD_A, l, &rhs, nullptr, &x, nullptr, &y, &e, &c)) throw std::runtime_error("cholmod_solve2 failed");
    solve_times.push_back(clock.seconds());
  }
  row.solve_seconds = median(solve_times);
  row.solve_with = "cholmod_solve2 (3 cols)";
  row.error = relative_error(static_cast<const double*>(x->x), columns.expected);
  std::vector<int> permutation(static_cast<const int*>(l->Perm), static_cast<const int*>(l->Perm) + a.n);
  if (l->is_super) {
    // What a supernodal factorisation would add before the codec's per-frame solve could read it:
    // the change to a packed simplicial LDLᵀ (as sparse_cholesky_cholmod.cpp asks for).
    Stopwatch clock;
    if (!cholmod_change_factor(CHOLMOD_REAL, false, false, true, true, l, &c) || l->is_ll || l->is_super)
      throw std::runtime_error("cholmod_change_factor to a simplicial LDLᵀ failed");
    row.to_ldlt_seconds = clock.seconds();
  }
  cholmod_free_dense(&x, &c);
  cholmod_free_dense(&y, &c);
  cholmod_free_dense(&e, &c);
  cholmod_free_factor(&l, &c);
  cholmod_finish(&c);
  return permutation;
}

// Eigen's ordering interface with a permutation computed elsewhere (CHOLMOD's), to see what the
// Eigen backend, which has AMD only, would gain from a better ordering.
const std::vector<int>* given_permutation = nullptr;
struct GivenOrdering {
  using PermutationType = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;
  template <typename MatrixType>
  void operator()(const MatrixType&, PermutationType& inverse) const {
    // Eigen's Pinv: its index k is the row of A that is row k of P A Pᵀ, CHOLMOD's Perm.
    inverse.indices() = Eigen::Map<const Eigen::VectorXi>(given_permutation->data(), Eigen::Index(given_permutation->size()));
  }
};

template <typename Ordering>
void run_eigen(const Eigen::SparseMatrix<double>& a, const Columns& columns, int repeats, Row& row) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Ordering> ldlt;
  Stopwatch analyse_clock;
  ldlt.analyzePattern(a);
  row.analyse_seconds = analyse_clock.seconds();
  std::vector<double> factor_times;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch clock;
    ldlt.factorize(a);
    factor_times.push_back(clock.seconds());
    if (ldlt.info() != Eigen::Success) throw std::runtime_error("Eigen: not positive definite");
  }
  row.factor_seconds = median(factor_times);
  row.first_factor_seconds = factor_times.front();
  row.lnz = double(ldlt.matrixL().nestedExpression().nonZeros()) + double(a.rows());  // with the unit diagonal, as CHOLMOD counts
  row.factor_megabytes = 12.0 * row.lnz / 1e6;
  const Eigen::Map<const Eigen::MatrixXd> b(columns.b.data(), a.rows(), 3);
  Eigen::MatrixXd x(a.rows(), 3);
  std::vector<double> solve_times;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch clock;
    x = ldlt.solve(b);
    solve_times.push_back(clock.seconds());
  }
  row.solve_seconds = median(solve_times);
  row.solve_with = "Eigen solve (3 cols)";
  row.error = relative_error(x.data(), columns.expected);
}

// The codec's own path, as the decoder runs it: ReconstructionSystem::build, then factor() through
// the backend, then LdltFactor::solve3 (x y z side by side) on each frame.
Row run_codec(const KeyFrame& key, const std::vector<uint8_t>& face_used, const std::vector<uint32_t>& anchors,
              SolverBackend backend, int repeats, FactorRecording& run) {
  ReconstructionSystem system(backend);
  if (!system.build(key.positions, key.faces, face_used, anchors)) throw std::runtime_error(system.error());
  bench::factor_recording = &run;
  const bool ok = system.factor();
  bench::factor_recording = nullptr;
  if (!ok) throw std::runtime_error(system.error());
  Row row;
  row.what = backend == SolverBackend::kEigen ? "codec today: Eigen LDL^T" : "codec today: CHOLMOD simpl. LDL^T";
  row.ordering = backend == SolverBackend::kEigen ? "Eigen AMD" : "CHOLMOD default";
  row.factor_seconds = row.first_factor_seconds = run.factor_seconds;  // once: the decoder's whole factor()
  const LdltFactor& f = *run.factor;
  row.lnz = double(f.panel_value_start.back()) + f.n;
  row.factor_megabytes = (8.0 * row.lnz + 4.0 * f.panel_row_start.back() + 12.0 * f.panel_first_column.size()) / 1e6;
  std::vector<double> b, scratch;
  std::vector<double> solve_times;
  for (int r = 0; r < repeats; ++r) {
    b = key.positions;
    Stopwatch clock;
    f.solve3(b.data(), scratch);
    solve_times.push_back(clock.seconds());
  }
  row.solve_seconds = median(solve_times);
  row.solve_with = "LdltFactor::solve3";
  return row;
}

int run(int argc, char** argv) {
  std::string input, rest;
  int repeats = 3;
  bool supernodal_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--supernodal-only")
      supernodal_only = true;
    else if (input.empty())
      input = arg;
    else if (rest.empty())
      rest = arg;
    else
      throw std::runtime_error("usage: factorisation_bench INPUT [REST_OBJ] [--repeats N] [--supernodal-only]");
  }
  if (input.empty()) throw std::runtime_error("usage: factorisation_bench INPUT [REST_OBJ] [--repeats N] [--supernodal-only]");

  const KeyFrame key = read_key_frame(input, rest);
  const size_t vertex_count = key.positions.size() / 3, face_count = key.faces.size() / 3;
  // The encoder's choices on the key frame: faces whose frame is usable, and its anchors with
  // its default 16 extra. (The encoder builds on Draco's decoded key frame and also skips faces of
  // frame condition above 1e4; the raw frame here has the same pattern but for those faces.)
  std::vector<uint8_t> face_used(face_count, 0);
  size_t used = 0;
  for (size_t j = 0; j < face_count; ++j) {
    const uint32_t* f = &key.faces[3 * j];
    const double* p = key.positions.data();
    face_used[j] = frame_is_usable(p + 3 * f[0], p + 3 * f[1], p + 3 * f[2]);
    used += face_used[j];
  }
  const std::vector<uint32_t> anchors = choose_anchors(key.positions, key.faces, face_used, 16);

  std::printf("key frame: %s: %zu vertices, %zu faces (%zu used), %zu anchors\n", input.c_str(), vertex_count,
              face_count, used, anchors.size());
  std::printf("factor %d time(s), solve %d time(s), medians; the solve is of 3 right-hand sides (x y z), b = A p with p\n"
              "the key frame's free positions, and error is |x - p| / |p|; to LDLt: a supernodal factor changed into\n"
              "the simplicial LDL^T that the codec's solve3 reads; nnz(L) counts the diagonal; 1st fact.: the first\n"
              "factorisation, which allocates L (the codec's row: its whole factor() once); factor s: the median\n",
              repeats, repeats);

  std::vector<Row> rows;
  FactorRecording codec;
  codec.keep_system = true;  // the matrix, read below
  Row today;
  if (!supernodal_only) today = run_codec(key, face_used, anchors, SolverBackend::kCholmod, repeats, codec);
  else {
    // The matrix only: the codec's factorisation (BLAS-free, simplicial) is not run in this mode.
    ReconstructionSystem system(SolverBackend::kCholmod);
    if (!system.build(key.positions, key.faces, face_used, anchors)) throw std::runtime_error(system.error());
    codec.capture_only = true;
    bench::factor_recording = &codec;
    system.factor();
    bench::factor_recording = nullptr;
  }
  LowerTriangle& a = codec.system;
  std::printf("system: n = %u, nnz(A) lower = %zu\n", a.n, a.row.size());
  std::printf("BLAS: %s\n\n", loaded_blas().c_str());

  // The free vertices' key positions, in the system's row order (vertices without the anchors).
  Columns columns;
  columns.expected.resize(size_t(a.n) * 3);
  {
    std::vector<uint8_t> is_anchor(vertex_count, 0);
    for (uint32_t v : anchors) is_anchor[v] = 1;
    size_t row = 0;
    for (size_t v = 0; v < vertex_count; ++v)
      if (!is_anchor[v]) {
        for (int k = 0; k < 3; ++k) columns.expected[size_t(k) * a.n + row] = key.positions[3 * v + k];
        ++row;
      }
    cholmod_common c;
    cholmod_start(&c);
    cholmod_sparse matrix = cholmod_view(a);
    columns.b.assign(columns.expected.size(), 0.0);
    cholmod_dense x = dense_view(columns.expected, a.n), y = dense_view(columns.b, a.n);
    double one[2] = {1, 0}, zero[2] = {0, 0};  // CHOLMOD takes them by non-const pointer
    cholmod_sdmult(&matrix, 0, one, zero, &x, &y, &c);
    cholmod_finish(&c);
  }

  std::printf("| %-34s | %-16s | %11s | %8s | %9s | %9s | %9s | %9s | %9s | %8s | %-23s | %7s |\n", "factorisation", "ordering",
              "nnz(L)", "L MB", "flops", "analyse s", "1st fact.", "factor s", "to LDLt s", "solve ms", "solve with", "error");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n", std::string(36, '-').c_str(), std::string(18, '-').c_str(),
              std::string(13, '-').c_str(), std::string(10, '-').c_str(), std::string(11, '-').c_str(),
              std::string(11, '-').c_str(), std::string(11, '-').c_str(), std::string(11, '-').c_str(),
              std::string(11, '-').c_str(), std::string(10, '-').c_str(), std::string(25, '-').c_str(), std::string(9, '-').c_str());
  if (!supernodal_only) print_row(today);

  const int orderings[] = {-1, CHOLMOD_AMD, CHOLMOD_METIS, CHOLMOD_NESDIS};
  std::vector<int> metis_permutation, nesdis_permutation;
  for (bool supernodal : {false, true}) {
    if (supernodal_only && !supernodal) continue;
    for (int ordering : orderings) {
      Row row;
      std::vector<int> permutation = run_cholmod(a, columns, supernodal, ordering, repeats, row);
      if (ordering == CHOLMOD_METIS) metis_permutation = std::move(permutation);
      if (ordering == CHOLMOD_NESDIS) nesdis_permutation = std::move(permutation);
      print_row(row);
    }
    for (const auto* given : {&metis_permutation, &nesdis_permutation}) {
      Row row;
      run_cholmod(a, columns, supernodal, -1, repeats, row, *given);
      row.ordering = given == &metis_permutation ? "given METIS" : "given NESDIS";
      print_row(row);
    }
  }
  if (supernodal_only) return 0;

  FactorRecording eigen_codec;
  print_row(run_codec(key, face_used, anchors, SolverBackend::kEigen, repeats, eigen_codec));
  eigen_codec = {};
  // Eigen's own copy of the full pattern's lower triangle, as its backend makes.
  const Eigen::SparseMatrix<double> eigen_a = Eigen::Map<const Eigen::SparseMatrix<double>>(
      Eigen::Index(a.n), Eigen::Index(a.n), Eigen::Index(a.row.size()), reinterpret_cast<const int*>(a.column_start.data()),
      reinterpret_cast<const int*>(a.row.data()), a.value.data());
  {
    Row row;
    row.what = "Eigen SimplicialLDLT";
    row.ordering = "Eigen AMD";
    run_eigen<Eigen::AMDOrdering<int>>(eigen_a, columns, repeats, row);
    print_row(row);
  }
  for (auto* given : {&metis_permutation, &nesdis_permutation}) {
    Row row;
    row.what = "Eigen SimplicialLDLT";
    row.ordering = given == &metis_permutation ? "CHOLMOD METIS" : "CHOLMOD NESDIS";
    given_permutation = given;
    run_eigen<GivenOrdering>(eigen_a, columns, repeats, row);
    print_row(row);
  }
  return 0;
}

}  // namespace
}  // namespace ltmc

int main(int argc, char** argv) {
  try {
    return ltmc::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "factorisation_bench: %s\n", e.what());
    return 1;
  }
}
