#pragma once

#include <vector>

#include <Eigen/Dense>

namespace hps::mpc {

// Keeps the SQP's QP convex: projects each diagonal block B of a block-
// diagonal Hessian onto {eigenvalues ≥ floor} by clipping its eigenvalues,
// B ← V diag(max(λ, floor)) Vᵀ with floor = relative_floor × max|λ| (the
// nearest such matrix in the Frobenius norm). A block that passes a cheaper
// test first — B − relative_floor·‖B‖_F·I has a Cholesky factorization
// (‖B‖_F ≥ max|λ|) — is left bit for bit as it is, so where the exact
// Hessian is convex the SQP takes exact Newton steps.
//
// Sized once for the block sizes; project() allocates nothing for blocks of
// up to kInlineSize variables (Eigen's eigensolver needs heap workspace for
// dynamic sizes, so small blocks use fixed-capacity matrices).
class BlockConvexification {
 public:
  static constexpr int kInlineSize = 16;

  explicit BlockConvexification(const std::vector<int>& block_sizes);

  // Projects the blocks of the square matrix `hessian` (blocks in order along
  // the diagonal, as given to the constructor); returns how many changed.
  int project(Eigen::Ref<Eigen::MatrixXd> hessian, double relative_floor);

 private:
  template <class Matrix>
  struct Workspace {
    int size = 0;
    Matrix block, shifted, scaled_vectors;
    Eigen::SelfAdjointEigenSolver<Matrix> eigen;
    typename Eigen::SelfAdjointEigenSolver<Matrix>::RealVectorType clipped;
    typename Eigen::SelfAdjointEigenSolver<Matrix>::RealVectorType inverse_pivots;  // the test's, unused
    explicit Workspace(int n);
    // True when the block changed.
    bool project(Eigen::Ref<Eigen::MatrixXd> target, double relative_floor);
  };
  using Inline = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kInlineSize, kInlineSize>;

  std::vector<int> block_sizes_;
  // One workspace per distinct block size.
  std::vector<Workspace<Inline>> inline_workspaces_;
  std::vector<Workspace<Eigen::MatrixXd>> heap_workspaces_;
};

}  // namespace hps::mpc
