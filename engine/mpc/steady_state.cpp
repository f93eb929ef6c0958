#include "hps/mpc/steady_state.hpp"

#include <sstream>
#include <stdexcept>

namespace hps::mpc {

Eigen::VectorXd newton_root(const NewtonSystem& system, Eigen::VectorXd z, double tolerance) {
  Eigen::VectorXd g;
  Eigen::MatrixXd jacobian;
  for (int iteration = 0; iteration < 50; ++iteration) {
    system(z, g, jacobian);
    if (!g.allFinite()) break;
    if (g.norm() <= tolerance) return z;
    const Eigen::VectorXd step = jacobian.completeOrthogonalDecomposition().solve(g);
    z -= step;
    if (step.norm() <= 1e-15 * (1.0 + z.norm())) break;
  }
  return z;
}

Eigen::VectorXd find_steady_state(const Model& model, const Eigen::VectorXd& input, const Eigen::VectorXd& theta,
                                  const Eigen::VectorXd& start) {
  const int nx = model.nx(), nu = model.nu();
  const double scale = 1.0 + start.cwiseAbs().maxCoeff();
  Eigen::MatrixXd fu(nx, nu);
  const Eigen::VectorXd x = newton_root(
      [&](const Eigen::VectorXd& z, Eigen::VectorXd& f, Eigen::MatrixXd& fx) {
        f.resize(nx);
        fx.resize(nx, nx);
        model.linearize(z, input, theta, f, fx, fu);
      },
      start, 1e-12 * scale);
  Eigen::VectorXd f(nx);
  model.dynamics(x, input, theta, f);
  if (x.allFinite() && f.allFinite() && f.norm() <= 1e-8 * scale) return x;
  std::ostringstream message;
  message << "Newton's method found no steady state F(x, u, theta) = 0 from the start given (stopped at x = ["
          << x.transpose() << "] with residual |F| = " << f.norm() << ")";
  throw std::invalid_argument(message.str());
}

}  // namespace hps::mpc
