#pragma once

#include <vector>

#include <Eigen/Dense>

namespace hps::mpc {

// Keeps the SQP's QP convex: projects each diagonal block B of a block-
// diagonal Hessian onto {eigenvalues ≥ floor}, floor = relative_floor ×
// max|eig(B)|, by clipping its eigenvalues (B = V diag(max(λ, floor)) Vᵀ).
// This is the nearest such matrix in the Frobenius norm. A block that already
// satisfies it (B − floor·I has a Cholesky factorization) is left bit for bit
// as it is, so where the exact Hessian is convex the SQP is exact Newton.
// Sized once for the block sizes; project() allocates nothing.
class BlockConvexification {
 public:
  explicit BlockConvexification(const std::vector<int>& block_sizes);

  // Projects the blocks of the square matrix `hessian` (blocks in order along
  // the diagonal, as given to the constructor); returns how many changed.
  int project(Eigen::Ref<Eigen::MatrixXd> hessian, double relative_floor);

 private:
  // One set of workspaces per distinct block size.
  struct Workspace {
    int size = 0;
    Eigen::MatrixXd block, shifted, scaled_vectors;
    Eigen::LLT<Eigen::MatrixXd> cholesky;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
    Eigen::VectorXd clipped;
    explicit Workspace(int n);
  };
  Workspace& workspace(int size);

  std::vector<int> block_sizes_;
  std::vector<Workspace> workspaces_;
};

}  // namespace hps::mpc
