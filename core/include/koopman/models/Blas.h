#pragma once
/// @file Blas.h
/// @brief The dense kernels of a fit on the machine's optimized BLAS and LAPACK (OpenBLAS and
/// LAPACKE, dispatched on the CPU at run time): the Gram's rank updates, the cross products,
/// the symmetric eigen-decomposition and the Cholesky solve. Called directly rather than
/// through EIGEN_USE_BLAS so that no other Eigen code (or plugin) changes with the build.
#include "koopman/Types.h"

#include <functional>
#include <string>

namespace koopman::blas {

/// Whether an operand enters a product as it is or transposed.
enum class Op { None, Transpose };

/// C = alpha · op(A) op(B) + beta · C (DGEMM). Throws NumericalError when the shapes disagree.
void gemm(Op opA, const Eigen::Ref<const Matrix>& a, Op opB, const Eigen::Ref<const Matrix>& b,
          Eigen::Ref<Matrix> c, double alpha = 1.0, double beta = 0.0);

/// lower(C) = AᵀA + beta · C for op = Transpose (the Gram of A's rows), A Aᵀ + beta · C for
/// op = None (DSYRK). The strict upper triangle of C is not touched.
void syrkLower(Op op, const Eigen::Ref<const Matrix>& a, Eigen::Ref<Matrix> c, double beta);

/// Eigenvalues (ascending) and orthonormal eigenvectors (columns) of a symmetric matrix.
struct SymmetricEigen {
    Vector values;
    Matrix vectors;
};

/// The eigen-decomposition of the symmetric matrix whose lower triangle `a` holds (LAPACK
/// DSYEVR, all eigenpairs; `a` is consumed as workspace). False when LAPACK reports failure.
[[nodiscard]] bool symmetricEigen(Matrix&& a, SymmetricEigen& out);

/// The eigenvalues (ascending) alone of the symmetric matrix whose lower triangle `a` holds
/// (DSYEVR without vectors; `a` is consumed). False when LAPACK reports failure.
[[nodiscard]] bool symmetricEigenvalues(Matrix&& a, Vector& values);

/// Weights f(λ) for the ascending eigenvalues λ of a symmetric matrix.
using SpectralWeights = std::function<Vector(const Vector& ascendingEigenvalues)>;

/// X = V diag(f(Λ)) Vᵀ C for the eigen-decomposition A = V Λ Vᵀ of the symmetric matrix whose
/// lower triangle `a` holds: with f(λ) = 1/λ on the kept eigenvalues, the pseudo-inverse
/// applied to C. The eigenvalues are DSYEVR's (Householder tridiagonalization, then MRRR).
/// When C has fewer than half as many columns as A, V is never formed: the Householder
/// reflectors and the tridiagonal's eigenvectors are applied to C instead, which saves the
/// 2n³ back-transformation. False when LAPACK reports failure.
[[nodiscard]] bool symmetricSpectralSolve(const Matrix& a, const Matrix& c,
                                          const SpectralWeights& weights, Matrix& x);

/// The eigenvalues of a general square matrix (LAPACK DGEEV without eigenvectors: a blocked
/// Hessenberg reduction and the multishift QR); `a` is consumed. False when LAPACK reports
/// failure (the QR iteration did not converge).
[[nodiscard]] bool generalEigenvalues(Matrix&& a, Eigen::VectorXcd& out);

/// X = A⁻¹ B for the symmetric positive-definite A whose lower triangle `a` holds (DPOTRF,
/// DPOTRS), overwriting `b` with X. False (b unchanged) when A is not numerically positive
/// definite; `a` is consumed.
[[nodiscard]] bool choleskySolve(Matrix&& a, Matrix& b);

/// Which singular vectors thinSvd computes.
enum class SingularVectors { None, Left, Right, Both };

/// A = U diag(values) Vᵀ, thin: k = min(rows, cols) values (descending), U rows x k, V cols x k
/// (empty when not asked for).
struct ThinSvd {
    Vector values;
    Matrix u;
    Matrix v;
};

/// The thin SVD of `a` (LAPACK DGESVD: Householder bidiagonalization, then implicit-shift QR —
/// the robust one on exactly rank-deficient data, where Eigen 3.4.0's BDCSVD returned NaN);
/// `a` is consumed. False when `a` holds a non-finite value or the QR iteration did not
/// converge. Kept out of Eigen's templates on purpose: every file that instantiated Eigen's
/// SVDs paid for them again at compile time (docs/sanitizers-and-fuzzing.md has the numbers).
[[nodiscard]] bool thinSvd(Matrix&& a, SingularVectors which, ThinSvd& out);

/// Householder QR of `a` in place (LAPACK DGEQRF): R in the upper triangle of its first
/// min(rows, cols) rows; what lies below the diagonal is LAPACK's reflectors, to be discarded
/// by the caller. False when LAPACK reports failure.
[[nodiscard]] bool householderInPlace(Eigen::Ref<Matrix> a);

/// The BLAS library's own description (OpenBLAS: version, build options and the CPU kernel
/// it dispatched to), for provenance and for keying measurements of its speed.
[[nodiscard]] std::string libraryInfo();

} // namespace koopman::blas
