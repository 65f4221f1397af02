// Algebraic connectivity (docs/metrics.md §M): λ₂ of the Laplacian of G.
//
// Dense for small N. For large N, Lanczos (Spectra) on operators with L's
// known null vector 1 projected out, so nothing converges to λ₁ = 0:
// first the cheap one, P(cI − L)P (c ≥ λ_max, only sparse products), whose
// largest eigenvalue is c − λ₂; when that is slow or λ₂ too small against c to
// be resolved from it, shift-invert P(L − σI)⁻¹P on a sparse Cholesky factor
// (CHOLMOD, supernodal), exact to rounding; its fill-in is the cost at N = 10⁴.
#include <Eigen/CholmodSupport>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "flocksim/swarm_metrics.hpp"

namespace flocksim {

namespace {

double dense_fiedler(const LinkGraph& g) {
  const int n = g.size();
  Eigen::MatrixXd lap = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    lap(i, i) = g.degree(i);
    for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) lap(i, g.adjacency[e]) = -1.0;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(lap, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) throw std::runtime_error("fiedler_value: dense eigen-solver failed");
  return std::max(0.0, solver.eigenvalues()(1));
}

// L = D − A with both triangles stored, written straight into its compressed
// columns: G is symmetric and its rows ascend, so column i is row i with the
// diagonal put in its place (what setFromTriplets made of the same entries, at
// 10⁴ agents a sort of 5·10⁵ triplets).
Eigen::SparseMatrix<double> sparse_laplacian(const LinkGraph& g) {
  const int n = g.size();
  Eigen::SparseMatrix<double> lap(n, n);
  lap.resizeNonZeros(static_cast<Eigen::Index>(g.adjacency.size()) + n);
  int* outer = lap.outerIndexPtr();
  int* inner = lap.innerIndexPtr();
  double* value = lap.valuePtr();
  int k = 0;
  for (int i = 0; i < n; ++i) {
    outer[i] = k;
    const int* b = g.adjacency.data() + g.offsets[i];
    const int* e = g.adjacency.data() + g.offsets[i + 1];
    const int* mid = std::lower_bound(b, e, i);
    for (const int* j = b; j != mid; ++j, ++k) inner[k] = *j, value[k] = -1.0;
    inner[k] = i, value[k] = static_cast<double>(g.degree(i)), ++k;
    for (const int* j = mid; j != e; ++j, ++k) inner[k] = *j, value[k] = -1.0;
  }
  outer[n] = k;
  return lap;
}

void project_out_ones(Eigen::Ref<Eigen::VectorXd> v) { v.array() -= v.mean(); }

// y = P (cI − L) P x: on 1⊥ its eigenvalues are c − λ_k ≥ 0, and it maps 1 to 0.
class ProjectedReflected {
 public:
  using Scalar = double;
  ProjectedReflected(const Eigen::SparseMatrix<double>& lap, double c) : lap_(lap), c_(c) {}
  Eigen::Index rows() const { return lap_.rows(); }
  Eigen::Index cols() const { return lap_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Index n = lap_.rows();
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(x_in, n);
    project_out_ones(x);
    Eigen::Map<Eigen::VectorXd> y(y_out, n);
    y = c_ * x - lap_ * x;
    project_out_ones(y);
  }

 private:
  const Eigen::SparseMatrix<double>& lap_;
  double c_;
};

// y = P (L − σI)⁻¹ P x with P = I − 11ᵀ/N: on 1⊥ it is the shift-invert
// operator, and it maps 1 to 0, so its largest eigenvalue is 1/(λ₂ − σ).
class ProjectedShiftInvert {
 public:
  using Scalar = double;

  explicit ProjectedShiftInvert(const Eigen::SparseMatrix<double>& lap)
      : n_(static_cast<int>(lap.rows())), lap_(lap) {}

  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }

  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> shifted = lap_;
    for (int i = 0; i < n_; ++i) shifted.coeffRef(i, i) -= sigma;
    factor_.compute(shifted);
    if (factor_.info() != Eigen::Success) throw std::runtime_error("fiedler_value: sparse Cholesky failed");
  }

  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, n_);
    Eigen::Map<Eigen::VectorXd> y(y_out, n_);
    Eigen::VectorXd projected = x;
    project_out_ones(projected);
    y = factor_.solve(projected);
    project_out_ones(y);
  }

 private:
  int n_;
  const Eigen::SparseMatrix<double>& lap_;
  // Reads the lower triangle of the (full) shifted matrix. Supernodal: the
  // dense blocks of a swarm's fill go to BLAS, not an entry-by-entry loop
  // (docs/metrics.md#cost); L − σI with σ < 0 is positive definite.
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> factor_;
};

}  // namespace

// Whether λ₂ < `bound` is proven by a Rayleigh quotient: λ₂ ≤ xᵀLx / xᵀx for
// every x ⊥ 1, x ≠ 0. x is cos(π s), s the position along an axis scaled to
// [0, 1], less its mean: the Fiedler function of a uniformly filled box, so on
// a wide planar swarm the quotient is within a few per cent of λ₂ (the ARGoS
// 10⁴ start: 0.124 against 0.121), while a linear x would give 12/π² of it.
// Rounding: both sums are of non-negative terms (< N·ε relative), and what is
// left of 1 in x (~ε) lowers the quotient by ~ε² relative; the 10⁻⁶ covers both.
bool fiedler_value_proven_below(const LinkGraph& g, const std::vector<Vec3>& positions, double bound) {
  const int n = g.size();
  if (static_cast<int>(positions.size()) != n || n < 2) return false;
  Eigen::VectorXd x(n);
  for (int axis = 0; axis < 3; ++axis) {
    double lo = positions[0][axis], hi = lo;
    for (const Vec3& p : positions) {
      if (!p.allFinite()) return false;
      lo = std::min(lo, p[axis]);
      hi = std::max(hi, p[axis]);
    }
    if (!(hi > lo)) continue;
    for (int i = 0; i < n; ++i)
      x(i) = std::cos(std::numbers::pi * (positions[static_cast<std::size_t>(i)][axis] - lo) / (hi - lo));
    project_out_ones(x);
    double quadratic = 0.0;  // xᵀLx = Σ over links (x_i − x_j)², each once
    for (int i = 0; i < n; ++i)
      for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e)
        if (const int j = g.adjacency[static_cast<std::size_t>(e)]; j > i) quadratic += (x(i) - x(j)) * (x(i) - x(j));
    const double norm2 = x.squaredNorm();
    if (norm2 > 0.0 && quadratic / norm2 * (1.0 + 1e-6) < bound) return true;
  }
  return false;
}

namespace {

// The sparse solve; `warm` (size n, or empty) starts Lanczos from a previous
// Fiedler vector, `shift_invert` skips the plain step (it failed last time).
// With `positions`, a plain step that a Rayleigh quotient proves hopeless is
// skipped too (fiedler_value_proven_below).
// On return `warm` holds this graph's Fiedler vector and `shift_invert` the path taken.
double sparse_fiedler(const LinkGraph& g, std::vector<double>& warm, bool& shift_invert,
                      const std::vector<Vec3>* positions = nullptr) {
  const int n = g.size();
  if (n == 2) return 2.0;  // connected K₂; Lanczos needs more room than n − 1 = 1 vector
  const Eigen::SparseMatrix<double> lap = sparse_laplacian(g);
  int max_degree = 0;
  for (int i = 0; i < n; ++i) max_degree = std::max(max_degree, g.degree(i));
  constexpr double kTol = 1e-13;
  // A start vector in 1⊥ (the operators project 1 out anyway); Spectra's own
  // default otherwise, so a cold solve is what it always was.
  // Half of it a fixed pseudo-random vector: started on an exact eigenvector
  // (the same graph twice, or a nearly degenerate λ₂ = λ₃) Lanczos would see no
  // other direction and could settle on the wrong eigenvalue; mixed, every
  // direction is there and λ₂'s still dominates.
  const bool have_start = static_cast<int>(warm.size()) == n;
  Eigen::VectorXd start;
  if (have_start) {
    start = Eigen::Map<const Eigen::VectorXd>(warm.data(), n);
    project_out_ones(start);
    Eigen::VectorXd noise(n);
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < n; ++i) {
      state += 0x9E3779B97F4A7C15ull;  // splitmix64
      std::uint64_t z = state;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      noise(i) = static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53 - 0.5;
    }
    project_out_ones(noise);
    const double a = start.norm(), b = noise.norm();
    if (a > 0.0 && b > 0.0) start = start / a + noise / b;
  }
  const auto keep = [&](const Eigen::VectorXd& v) { warm.assign(v.data(), v.data() + n); };

  // Gershgorin: λ_max ≤ 2·max degree. Spectra stops at a residual ≤ tol·θ ≈ tol·c,
  // which bounds λ₂'s error; accept only when that is ≤ 1e-10·λ₂. The restart
  // budget (~1000 products) keeps a slow case from costing more than the fallback.
  const double c = 2.0 * max_degree;
  // So the plain step's answer is taken only for λ₂ ≥ kTol·c·1e10. Proven
  // smaller (with its convergence slack, ~kTol·c, to spare), the step could
  // only fail: shift-invert then runs from the same start, so λ₂ is the same.
  if (!shift_invert && positions != nullptr && fiedler_value_proven_below(g, *positions, 0.999 * kTol * c / 1e-10))
    shift_invert = true;
  if (!shift_invert) {
    ProjectedReflected op(lap, c);
    Spectra::SymEigsSolver<ProjectedReflected> eigs(op, 1, std::min(20, n));
    if (have_start && start.norm() > 0.0)
      eigs.init(start.data());
    else
      eigs.init();
    eigs.compute(Spectra::SortRule::LargestAlge, 50, kTol);
    if (eigs.info() == Spectra::CompInfo::Successful) {
      const double lambda2 = c - eigs.eigenvalues()(0);
      if (lambda2 * 1e-10 >= kTol * c) {
        keep(eigs.eigenvectors().col(0));
        return lambda2;
      }
    }
  }

  // σ < 0 keeps L − σI positive definite; small against λ₂ so that 1/(λ − σ)
  // separates λ₂ from λ₃ well, yet large enough that the factor never sees a zero pivot.
  const double sigma = -1e-9;
  ProjectedShiftInvert op(lap);
  for (const int ncv : {20, 60}) {
    Spectra::SymEigsShiftSolver<ProjectedShiftInvert> eigs(op, 1, std::min(ncv, n), sigma);
    if (have_start && start.norm() > 0.0)
      eigs.init(start.data());
    else
      eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 10000, kTol);
    if (eigs.info() == Spectra::CompInfo::Successful) {
      shift_invert = true;
      keep(eigs.eigenvectors().col(0));
      return std::max(0.0, eigs.eigenvalues()(0));
    }
  }
  throw std::runtime_error("fiedler_value: sparse eigen-solver did not converge");
}

// The checks every path shares: N ≤ 1 and a disconnected G have λ₂ = 0 without a solve.
bool trivially_zero(const LinkGraph& graph) {
  // Disconnected ⇔ λ₂ = 0: the component count is exact and cheaper than any solve.
  return graph.size() <= 1 || connected_components(graph).count > 1;
}

bool use_dense(int n, const ConnectivityOptions& options) {
  return options.method == EigenMethod::kDense || (options.method == EigenMethod::kAuto && n <= options.dense_max_agents);
}

}  // namespace

double fiedler_value(const LinkGraph& graph, const ConnectivityOptions& options) {
  if (trivially_zero(graph)) return 0.0;
  if (use_dense(graph.size(), options)) return dense_fiedler(graph);
  std::vector<double> cold;
  bool shift_invert = false;
  return sparse_fiedler(graph, cold, shift_invert);
}

double FiedlerTracker::fiedler_value(const LinkGraph& graph) { return solve(graph, nullptr); }

double FiedlerTracker::solve(const LinkGraph& graph, const std::vector<Vec3>* positions) {
  if (trivially_zero(graph)) return 0.0;
  if (use_dense(graph.size(), options_)) return dense_fiedler(graph);
  if (static_cast<int>(vector_.size()) != graph.size()) {
    vector_.clear();
    shift_invert_ = false;
  }
  return sparse_fiedler(graph, vector_, shift_invert_, positions);
}

double FiedlerTracker::algebraic_connectivity(const LinkGraph& graph) {
  const int n = graph.size();
  return n <= 1 ? 0.0 : fiedler_value(graph) / n;
}

double FiedlerTracker::algebraic_connectivity(const LinkGraph& graph, const std::vector<Vec3>& positions) {
  const int n = graph.size();
  return n <= 1 ? 0.0 : solve(graph, &positions) / n;
}

double algebraic_connectivity(const LinkGraph& graph, const ConnectivityOptions& options) {
  const int n = graph.size();
  return n <= 1 ? 0.0 : fiedler_value(graph, options) / n;
}

}  // namespace flocksim
