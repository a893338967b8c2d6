#pragma once
// For bench/amg_bench.cpp only (header only: each bench is one executable; built where Debian's
// libhypre-dev is installed, which the project does not depend on; bench/README.md, "Algebraic
// multigrid (hypre)"): one V-cycle of hypre's BoomerAMG (algebraic multigrid) as a
// preconditioner: z = M^-1 r for a sparse symmetric positive definite n x n matrix A (both triangles stored or lower only; only the
// lower triangle is read), e.g. the weighted Laplacian of the free vertices. setup() builds the
// hierarchy (coarsening, interpolation, Galerkin coarse matrices) once per matrix; apply() runs one
// cycle from z = 0 (symmetric smoothing, so M is symmetric and CG may use it).
//
// hypre is built with MPI: the first setup() in a process initialises MPI for one rank
// (MPI_COMM_SELF; OpenMPI's singleton without a daemon unless the process was started by mpirun)
// and finalises it at exit (so: no fork after it). Not thread-safe: one setup() or apply() at a time per process.
// Failure: setup() returns false (hypre reported an error, or A is empty); apply() then returns r.

// MPI's C interface only (OpenMPI's C++ bindings would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <vector>

namespace ffbench {

struct BoomerAmgOptions {
  enum class Coarsening { HMIS, PMIS };
  Coarsening coarsening = Coarsening::HMIS;
  int interpolation = 6;          // hypre's interpolation type: 6 = extended+i, 0 = classical
  double strong_threshold = 0.25; // strength of connection (0.25 suits 2D Laplacians)
  int aggressive_levels = 0;      // levels of aggressive coarsening from the finest
  int max_interpolation_elements = 4;  // per row of the interpolation (0 = no limit)
  int relaxation = 6;             // hypre's relaxation type: 6 = symmetric hybrid Gauss-Seidel
  int max_levels = 25;
};

class BoomerAmg {
 public:
  BoomerAmg();
  ~BoomerAmg();
  BoomerAmg(const BoomerAmg&) = delete;
  BoomerAmg& operator=(const BoomerAmg&) = delete;

  // MPI and hypre, once per process (~0.2 s with OpenMPI; setup() calls it): for callers that time
  // setup() alone.
  static void initialize();
  // Builds the hierarchy of A (replaces an earlier one). False on failure (no hierarchy then).
  bool setup(const Eigen::SparseMatrix<double>& A, const BoomerAmgOptions& options = {});
  bool ready() const { return ready_; }
  Eigen::Index size() const { return n_; }
  int levels() const;  // levels of the hierarchy (0 before setup)
  // One V-cycle from z = 0 on r (size()): an approximation of A^-1 r.
  Eigen::VectorXd apply(const Eigen::VectorXd& r) const;

 private:
  struct Hypre;
  std::unique_ptr<Hypre> h_;
  bool ready_ = false;
  Eigen::Index n_ = 0;
};

namespace detail {

inline void finalizeMpi() {
  HYPRE_Finalize();
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

// MPI (and hypre) once per process. A process not started by mpirun gets OpenMPI's singleton
// without its helper daemon (ess_singleton_isolated), unless the caller configured that itself.
inline void ensureMpi() {
  static std::once_flag once;
  std::call_once(once, [] {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      if (!std::getenv("OMPI_COMM_WORLD_SIZE")) setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      HYPRE_Init();
      std::atexit(finalizeMpi);
    } else {
      HYPRE_Init();
    }
  });
}

}  // namespace detail

struct BoomerAmg::Hypre {
  HYPRE_IJMatrix ij_matrix = nullptr;
  HYPRE_IJVector ij_b = nullptr, ij_x = nullptr;
  HYPRE_ParCSRMatrix A = nullptr;
  HYPRE_ParVector b = nullptr, x = nullptr;
  HYPRE_Solver amg = nullptr;
  int levels = 0;
  ~Hypre() {
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    if (ij_b) HYPRE_IJVectorDestroy(ij_b);
    if (ij_x) HYPRE_IJVectorDestroy(ij_x);
    if (ij_matrix) HYPRE_IJMatrixDestroy(ij_matrix);
  }
};

inline void BoomerAmg::initialize() { detail::ensureMpi(); }

inline BoomerAmg::BoomerAmg() = default;
inline BoomerAmg::~BoomerAmg() = default;

inline int BoomerAmg::levels() const { return h_ ? h_->levels : 0; }

namespace detail {

inline HYPRE_IJVector makeVector(HYPRE_Int n, HYPRE_ParVector& par) {
  HYPRE_IJVector v = nullptr;
  HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &v);
  HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
  HYPRE_IJVectorInitialize(v);
  HYPRE_IJVectorAssemble(v);
  HYPRE_IJVectorGetObject(v, reinterpret_cast<void**>(&par));
  return v;
}

inline double* vectorData(HYPRE_ParVector v) {
  return hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(v)));
}

}  // namespace detail

inline bool BoomerAmg::setup(const Eigen::SparseMatrix<double>& A, const BoomerAmgOptions& options) {
  ready_ = false;
  h_.reset();
  n_ = A.rows();
  if (n_ == 0 || A.cols() != n_) return false;
  detail::ensureMpi();
  // Both triangles, row by row (A is symmetric: column j of the full matrix is its row j).
  Eigen::SparseMatrix<double> full = A.selfadjointView<Eigen::Lower>();
  full.makeCompressed();
  const auto n = static_cast<HYPRE_Int>(n_);
  std::vector<HYPRE_Int> rows(n), columns_per_row(n);
  for (HYPRE_Int r = 0; r < n; ++r) {
    rows[r] = r;
    columns_per_row[r] = full.outerIndexPtr()[r + 1] - full.outerIndexPtr()[r];
  }
  std::vector<HYPRE_BigInt> columns(full.innerIndexPtr(), full.innerIndexPtr() + full.nonZeros());
  h_ = std::make_unique<Hypre>();
  HYPRE_Int err = HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &h_->ij_matrix);
  err |= HYPRE_IJMatrixSetObjectType(h_->ij_matrix, HYPRE_PARCSR);
  err |= HYPRE_IJMatrixSetRowSizes(h_->ij_matrix, columns_per_row.data());
  err |= HYPRE_IJMatrixInitialize(h_->ij_matrix);
  err |= HYPRE_IJMatrixSetValues(h_->ij_matrix, n, columns_per_row.data(), rows.data(), columns.data(),
                                 full.valuePtr());
  err |= HYPRE_IJMatrixAssemble(h_->ij_matrix);
  err |= HYPRE_IJMatrixGetObject(h_->ij_matrix, reinterpret_cast<void**>(&h_->A));
  h_->ij_b = detail::makeVector(n, h_->b);
  h_->ij_x = detail::makeVector(n, h_->x);
  err |= HYPRE_BoomerAMGCreate(&h_->amg);
  HYPRE_BoomerAMGSetPrintLevel(h_->amg, 0);
  HYPRE_BoomerAMGSetCoarsenType(h_->amg, options.coarsening == BoomerAmgOptions::Coarsening::HMIS ? 10 : 8);
  HYPRE_BoomerAMGSetInterpType(h_->amg, options.interpolation);
  HYPRE_BoomerAMGSetStrongThreshold(h_->amg, options.strong_threshold);
  HYPRE_BoomerAMGSetAggNumLevels(h_->amg, options.aggressive_levels);
  HYPRE_BoomerAMGSetPMaxElmts(h_->amg, options.max_interpolation_elements);
  HYPRE_BoomerAMGSetRelaxType(h_->amg, options.relaxation);
  HYPRE_BoomerAMGSetMaxLevels(h_->amg, options.max_levels);
  HYPRE_BoomerAMGSetMaxIter(h_->amg, 1);
  HYPRE_BoomerAMGSetTol(h_->amg, 0.0);
  err |= HYPRE_BoomerAMGSetup(h_->amg, h_->A, h_->b, h_->x);
  if (err) {
    HYPRE_ClearAllErrors();
    h_.reset();
    return false;
  }
  h_->levels = hypre_ParAMGDataNumLevels(static_cast<hypre_ParAMGData*>(static_cast<void*>(h_->amg)));
  ready_ = true;
  return true;
}

inline Eigen::VectorXd BoomerAmg::apply(const Eigen::VectorXd& r) const {
  if (!ready_ || r.size() != n_) return r;
  Eigen::Map<Eigen::VectorXd>(detail::vectorData(h_->b), n_) = r;
  Eigen::Map<Eigen::VectorXd> z(detail::vectorData(h_->x), n_);
  z.setZero();
  HYPRE_BoomerAMGSolve(h_->amg, h_->A, h_->b, h_->x);
  HYPRE_ClearAllErrors();  // a cycle that does not reach tolerance 0 is not an error for a preconditioner
  return z;
}

}  // namespace ffbench
