#include "recording_cholesky.h"

#include <memory>
#include <string>
#include <utility>

#include "run_timer.h"

namespace ltmc {
namespace bench {

FactorRecording* factor_recording = nullptr;

namespace {

// Wraps the codec's backend and records into factor_recording the matrix it is given, the time it
// takes and the factor it makes.
class RecordingCholesky : public SparseCholesky {
 public:
  explicit RecordingCholesky(std::unique_ptr<SparseCholesky> backend) : backend_(std::move(backend)) {}
  bool factor(LowerTriangle a, LdltFactor& out) override {
    FactorRecording* recording = factor_recording;
    if (recording && recording->keep_system) recording->system = a;
    if (recording && recording->capture_only) return false;
    Stopwatch clock;
    const bool ok = backend_->factor(std::move(a), out);
    if (recording) recording->factor_seconds = clock.seconds(), recording->factor = &out;
    return ok;
  }
  const std::string& error() const override { return backend_->error(); }
  void set_ordering(std::vector<uint32_t> row_order) override { backend_->set_ordering(std::move(row_order)); }

 private:
  std::unique_ptr<SparseCholesky> backend_;
};

}  // namespace
}  // namespace bench

std::unique_ptr<SparseCholesky> make_sparse_cholesky(SolverBackend backend) {
  if (backend == SolverBackend::kEigen) return std::make_unique<bench::RecordingCholesky>(make_eigen_cholesky());
  return std::make_unique<bench::RecordingCholesky>(make_cholmod_cholesky());
}

}  // namespace ltmc
