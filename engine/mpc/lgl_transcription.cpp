#include "hps/mpc/lgl_transcription.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "hps/invalid_setting.hpp"
#include "hps/spectral/lgl.hpp"

namespace hps::mpc {

namespace {

const Model& require_model(const std::shared_ptr<const Model>& model) {
  if (!model) throw InvalidSetting("model", "expected a model, got none");
  return *model;
}

}  // namespace

LglTranscription::LglTranscription(std::shared_ptr<const Model> model, const MpcProblem& problem)
    : model_(std::move(model)),
      problem_(validated(problem, require_model(model_).info())),
      nodes_(problem.nodes),
      nx_(model_->nx()),
      nu_(model_->nu()),
      variable_count_((problem.nodes - 1) * model_->nx() + problem.nodes * model_->nu()),
      h_(0.5 * problem.horizon) {
  const spectral::LglRule rule = spectral::lgl_rule(nodes_);
  tau_ = rule.nodes;
  weights_ = rule.weights;
  d_ = spectral::lgl_differentiation_matrix(tau_);

  variable_scale_.resize(variable_count_);
  lower_.resize(variable_count_);
  upper_.resize(variable_count_);
  for (int k = 0; k < nodes_; ++k) {
    if (k >= 1) {
      const int o = state_offset(k);
      variable_scale_.segment(o, nx_) = problem_.state_scale;
      lower_.segment(o, nx_) = problem_.state_lower.cwiseQuotient(problem_.state_scale);
      upper_.segment(o, nx_) = problem_.state_upper.cwiseQuotient(problem_.state_scale);
    }
    const int o = input_offset(k);
    variable_scale_.segment(o, nu_) = problem_.input_scale;
    lower_.segment(o, nu_) = problem_.input_lower.cwiseQuotient(problem_.input_scale);
    upper_.segment(o, nu_) = problem_.input_upper.cwiseQuotient(problem_.input_scale);
  }

  theta_ = model_->info().nominal_parameters;
  x0_ = Eigen::VectorXd::Zero(nx_);
  cached_z_.resize(variable_count_);
  states_.resize(nx_, nodes_);
  inputs_.resize(nu_, nodes_);
  f_.resize(nx_, nodes_);
  fx_.assign(nodes_, Eigen::MatrixXd(nx_, nx_));
  fu_.assign(nodes_, Eigen::MatrixXd(nx_, nu_));
  state_derivatives_.resize(nx_, nodes_);
  absolute_state_.resize(nx_);
  x_work_.resize(nx_);
  qx_work_.resize(nx_);
  u_work_.resize(nu_);
  ru_work_.resize(nu_);
  defect_work_.resize(defect_count());

  const Eigen::VectorXd& sx = problem_.state_scale;
  const Eigen::VectorXd& su = problem_.input_scale;
  scaled_q_ = sx.asDiagonal() * problem_.state_weight * sx.asDiagonal();
  scaled_r_ = su.asDiagonal() * problem_.input_weight * su.asDiagonal();
  scaled_p_ = Eigen::MatrixXd::Zero(nx_, nx_);
  Eigen::VectorXd node_scale(nx_ + nu_);
  node_scale << sx, su;
  node_scale_outer_ = node_scale * node_scale.transpose();
  model_hessian_.resize(nx_ + nu_, nx_ + nu_);
  hessian_weights_.resize(nx_);

  // The defect Jacobian's constant part: row (k, i), column X_j,i holds D_kj
  // (row scale 1/s_x,i and column scale s_x,i cancel). Only the model's
  // Jacobians at the nodes change between evaluations; they enter scaled by
  // h s_col/s_row.
  constant_jacobian_.setZero(defect_count(), variable_count_);
  for (int k = 0; k < nodes_; ++k) {
    for (int j = 1; j < nodes_; ++j) {
      for (int i = 0; i < nx_; ++i) constant_jacobian_(k * nx_ + i, state_offset(j) + i) = d_(k, j);
    }
  }
  state_jacobian_scale_ = h_ * sx.cwiseInverse() * sx.transpose();
  input_jacobian_scale_ = h_ * sx.cwiseInverse() * su.transpose();
}

void LglTranscription::set_parameters(const Eigen::VectorXd& theta, const TerminalIngredients& terminal) {
  theta_ = theta;
  terminal_ = terminal;
  const Eigen::VectorXd& sx = problem_.state_scale;
  scaled_p_ = sx.asDiagonal() * terminal_.p * sx.asDiagonal();
  cache_valid_ = false;
}

void LglTranscription::set_initial_state(const Eigen::VectorXd& x0) {
  x0_ = x0;
  cache_valid_ = false;
}

void LglTranscription::unpack(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::MatrixXd> states,
                              Eigen::Ref<Eigen::MatrixXd> inputs) const {
  states.col(0) = x0_;
  for (int k = 0; k < nodes_; ++k) {
    if (k >= 1) states.col(k) = z.segment(state_offset(k), nx_).cwiseProduct(problem_.state_scale);
    inputs.col(k) = z.segment(input_offset(k), nu_).cwiseProduct(problem_.input_scale);
  }
}

void LglTranscription::pack(const Eigen::Ref<const Eigen::MatrixXd>& states,
                            const Eigen::Ref<const Eigen::MatrixXd>& inputs, Eigen::Ref<Eigen::VectorXd> z) const {
  for (int k = 0; k < nodes_; ++k) {
    if (k >= 1) z.segment(state_offset(k), nx_) = states.col(k).cwiseQuotient(problem_.state_scale);
    z.segment(input_offset(k), nu_) = inputs.col(k).cwiseQuotient(problem_.input_scale);
  }
}

void LglTranscription::evaluate_nodes(const Eigen::Ref<const Eigen::VectorXd>& z) {
  if (cache_valid_ && z == cached_z_) return;
  cached_z_ = z;
  unpack(z, states_, inputs_);
  const Eigen::VectorXd& target = model_->info().target_state;
  for (int k = 0; k < nodes_; ++k) {
    absolute_state_ = target + states_.col(k);
    model_->linearize(absolute_state_, inputs_.col(k), theta_, f_.col(k), fx_[k], fu_[k]);
  }
  // A coefficient-wise product: at nx × N × N Eigen's blocked product costs
  // more in packing and dispatch than in arithmetic.
  state_derivatives_.noalias() = states_.lazyProduct(d_.transpose());
  cache_valid_ = true;
}

double LglTranscription::cost(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::VectorXd* gradient) {
  evaluate_nodes(z);
  const Eigen::MatrixXd& q = problem_.state_weight;
  const Eigen::MatrixXd& r = problem_.input_weight;
  double value = 0.0;
  if (gradient) gradient->setZero(variable_count_);
  for (int k = 0; k < nodes_; ++k) {
    const double hw = h_ * weights_(k);
    const auto x = states_.col(k);
    u_work_ = inputs_.col(k) - terminal_.steady_input;
    qx_work_.noalias() = q.lazyProduct(x);  // lazy: an nx × nx product is too small for Eigen's gemv
    ru_work_.noalias() = r.lazyProduct(u_work_);
    value += 0.5 * hw * (x.dot(qx_work_) + u_work_.dot(ru_work_));
    if (gradient) {
      if (k >= 1) gradient->segment(state_offset(k), nx_) = hw * qx_work_.cwiseProduct(problem_.state_scale);
      gradient->segment(input_offset(k), nu_) = hw * ru_work_.cwiseProduct(problem_.input_scale);
    }
  }
  const auto x_end = states_.col(nodes_ - 1);
  qx_work_.noalias() = terminal_.p.lazyProduct(x_end);
  value += 0.5 * x_end.dot(qx_work_);
  if (gradient) gradient->segment(state_offset(nodes_ - 1), nx_) += qx_work_.cwiseProduct(problem_.state_scale);
  return value;
}

void LglTranscription::defects(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> values,
                               Eigen::MatrixXd* jacobian) {
  evaluate_nodes(z);
  const Eigen::VectorXd& sx = problem_.state_scale;
  for (int k = 0; k < nodes_; ++k) {
    values.segment(k * nx_, nx_) = (state_derivatives_.col(k) - h_ * f_.col(k)).cwiseQuotient(sx);
  }
  if (!jacobian) return;
  *jacobian = constant_jacobian_;
  write_model_blocks(*jacobian);
}

bool LglTranscription::update_defects(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> values,
                                      Eigen::MatrixXd& jacobian) {
  defects(z, values, nullptr);
  return write_model_blocks(jacobian);
}

bool LglTranscription::write_model_blocks(Eigen::MatrixXd& jacobian) const {
  // Plain loops: at nx, nu ~2 Eigen's dynamic-size block expressions cost
  // several times their arithmetic. A sum is finite only if every term is
  // (as NlpPoint::all_finite argues).
  const Eigen::Index ld = jacobian.outerStride();
  double sum = 0.0;
  for (int k = 0; k < nodes_; ++k) {
    const int row = k * nx_;
    // Rows divided by the state scales, columns multiplied by theirs.
    if (k >= 1) {
      const int column = state_offset(k);
      for (int j = 0; j < nx_; ++j) {
        double* target = jacobian.data() + row + (column + j) * ld;
        const double* constant = constant_jacobian_.data() + row + (column + j) * constant_jacobian_.outerStride();
        for (int i = 0; i < nx_; ++i) {
          target[i] = constant[i] - state_jacobian_scale_(i, j) * fx_[k](i, j);
          sum += target[i];
        }
      }
    }
    const int column = input_offset(k);
    for (int j = 0; j < nu_; ++j) {
      double* target = jacobian.data() + row + (column + j) * ld;
      for (int i = 0; i < nx_; ++i) {
        target[i] = -(input_jacobian_scale_(i, j) * fu_[k](i, j));
        sum += target[i];
      }
    }
  }
  return std::isfinite(sum);
}

double LglTranscription::terminal_constraint(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::VectorXd* gradient) {
  const int o = state_offset(nodes_ - 1);
  x_work_ = z.segment(o, nx_).cwiseProduct(problem_.state_scale);
  qx_work_.noalias() = terminal_.p.lazyProduct(x_work_);
  const double factor = problem_.terminal_scale / terminal_.level;
  if (gradient) {
    gradient->setZero(variable_count_);
    gradient->segment(o, nx_) = factor * qx_work_.cwiseProduct(problem_.state_scale);
  }
  return factor * (0.5 * x_work_.dot(qx_work_) - terminal_.level);
}

std::vector<int> LglTranscription::block_sizes() const {
  std::vector<int> sizes(nodes_);
  for (int k = 0; k < nodes_; ++k) sizes[k] = block_size(k);
  return sizes;
}

void LglTranscription::lagrangian_hessian(const Eigen::Ref<const Eigen::VectorXd>& z,
                                          const Eigen::Ref<const Eigen::VectorXd>& defect_multipliers,
                                          double terminal_multiplier, Eigen::Ref<Eigen::MatrixXd> hessian) {
  evaluate_nodes(z);
  hessian.setZero();
  const Eigen::VectorXd& target = model_->info().target_state;
  for (int k = 0; k < nodes_; ++k) {
    // Defect row (k, i) is (Σ_j D_kj X_j − h F_i)/s_x,i: only −h F_i/s_x,i is
    // curved, so the defect part of the Hessian is ∇²(μᵀF) with this μ.
    hessian_weights_ = -h_ * defect_multipliers.segment(k * nx_, nx_).cwiseQuotient(problem_.state_scale);
    absolute_state_ = target + states_.col(k);
    model_->weighted_hessian(absolute_state_, inputs_.col(k), theta_, hessian_weights_, model_hessian_);
    // Physical → scaled variables, plus the cost's curvature h w_k Q and
    // h w_k R, and at the last node Vf's P (in the cost and, times μ·γ/a, in
    // the terminal row): one pass over the node's (x, u) block, as plain
    // loops (Eigen's dynamic-size block expressions cost more at 4 × 4).
    const double hw = h_ * weights_(k);
    const bool last = k == nodes_ - 1;
    const double terminal_factor = last ? 1.0 + terminal_multiplier * problem_.terminal_scale / terminal_.level : 0.0;
    const int first = k == 0 ? nx_ : 0;  // X_0 is fixed: block 0 is U_0 only
    const int o = block_offset(k) - first;  // hessian(o + a, o + b) is entry (a, b) of the node's block
    const int nz = nx_ + nu_;
    for (int b = first; b < nz; ++b) {
      for (int a = first; a < nz; ++a) {
        double value = model_hessian_(a, b) * node_scale_outer_(a, b);
        if (a >= nx_ && b >= nx_) {
          value += hw * scaled_r_(a - nx_, b - nx_);
        } else if (a < nx_ && b < nx_) {
          value += hw * scaled_q_(a, b);
          if (last) value += terminal_factor * scaled_p_(a, b);
        }
        hessian(o + a, o + b) = value;
      }
    }
  }
  // Q, R, P are symmetric only to rounding: make every block exactly so.
  for (int k = 0; k < nodes_; ++k) {
    const int o = block_offset(k), size = block_size(k);
    for (int i = 0; i < size; ++i) {
      for (int j = i + 1; j < size; ++j) {
        const double mean = 0.5 * (hessian(o + i, o + j) + hessian(o + j, o + i));
        hessian(o + i, o + j) = hessian(o + j, o + i) = mean;
      }
    }
  }
}

double LglTranscription::cost_curvature() const {
  double sum = 0.0;
  for (int k = 0; k < nodes_; ++k) {
    const double hw = h_ * weights_(k);
    if (k >= 1) {
      sum += hw * (problem_.state_weight.diagonal().array() * problem_.state_scale.array().square()).sum();
    }
    sum += hw * (problem_.input_weight.diagonal().array() * problem_.input_scale.array().square()).sum();
  }
  sum += (terminal_.p.diagonal().array() * problem_.state_scale.array().square()).sum();
  return sum / variable_count_;
}

ConstraintViolation LglTranscription::violation(const Eigen::Ref<const Eigen::VectorXd>& z) {
  ConstraintViolation v;
  defects(z, defect_work_, nullptr);
  v.defect = defect_work_.cwiseAbs().maxCoeff();
  v.bound = std::max((lower_ - z).maxCoeff(), (z - upper_).maxCoeff());
  v.bound = std::max(v.bound, 0.0);
  v.terminal = std::max(terminal_constraint(z, nullptr), 0.0);
  if (!defect_work_.allFinite()) v.defect = std::numeric_limits<double>::infinity();
  return v;
}

}  // namespace hps::mpc
