// The NLopt refiner: the trajectory NLP over its free variables through NLopt's C API, as SLSQP
// with constraints or L-BFGS on a quadratic penalty (see nlopt_refiner.h).
#include "refine/nlopt_refiner.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "refine/nlp_refine.h"

namespace g2dp {
namespace {

// The NLP in condensed (single-shooting) form: the controls are the variables, the states follow
// by rolling the dynamics out (dynamics rows exactly 0), and every other row and the speed
// bounds become inequalities c(u) <= 0 with gradients J_u + J_s S (S = ds/du).
class CondensedProblem {
 public:
  CondensedProblem(TrajectoryNlp* nlp, const RefineBudget* budget)
      : nlp_(nlp), budget_(budget), full_(nlp->initial_guess()) {
    const NlpLayout& l = nlp->layout();
    nu_ = 2 * l.intervals();
    full_to_free_.assign(nlp->num_variables(), -1);
    for (int j = 0; j < nu_; ++j) full_to_free_[l.control_offset + j] = j;
    const auto& glo = nlp->constraint_lower();
    const auto& ghi = nlp->constraint_upper();
    for (int r = 0; r < nlp->num_constraints(); ++r) {
      if (glo[r] == ghi[r]) continue;  // dynamics: satisfied by the rollout
      if (ghi[r] < TrajectoryNlp::kInfinity) rows_.push_back({r, true});
      if (glo[r] > -TrajectoryNlp::kInfinity) rows_.push_back({r, false});
    }
    for (int i = 0; i < l.control_offset; ++i) {  // bounded free states (speeds)
      if (nlp->variable_lower()[i] == nlp->variable_upper()[i]) continue;
      if (nlp->variable_upper()[i] < TrajectoryNlp::kInfinity) state_rows_.push_back({i, true});
      if (nlp->variable_lower()[i] > -TrajectoryNlp::kInfinity) state_rows_.push_back({i, false});
    }
    scale_.assign(nu_, 1.0);
    entries_of_row_.resize(nlp->num_constraints());
    for (int e = 0; e < nlp->jacobian_nonzeros(); ++e) {
      entries_of_row_[nlp->jacobian_rows()[e]].push_back(e);
    }
  }

  int n() const { return nu_; }
  int num_ineq() const { return static_cast<int>(rows_.size() + state_rows_.size()); }

  // NLopt's variables become z = u / d with d_j = 1 / sqrt(H_jj) (TrajectoryNlp::
  // ControlCurvature at the warm start), so that the objective's curvature is ~1 along every
  // variable: quasi-Newton methods start from the identity, and the controls' curvatures differ
  // by four orders of magnitude (an early curvature moves every later pose, a late one almost
  // nothing).
  void ScaleByCurvature() {
    std::vector<double> lo, hi, u0;
    Bounds(&lo, &hi, &u0);
    if (!Evaluate(u0.data())) return;
    const std::vector<double> h = nlp_->ControlCurvature(sensitivity_);
    for (int j = 0; j < nu_; ++j) scale_[j] = 1.0 / std::sqrt(std::max(h[j], 1e-6));
  }

  // Bounds and warm start of NLopt's variables z.
  void Bounds(std::vector<double>* lo, std::vector<double>* hi, std::vector<double>* x0) const {
    const int offset = nlp_->layout().control_offset;
    for (int j = 0; j < nu_; ++j) {
      lo->push_back(nlp_->variable_lower()[offset + j] / scale_[j]);
      hi->push_back(nlp_->variable_upper()[offset + j] / scale_[j]);
      x0->push_back(nlp_->initial_guess()[offset + j] / scale_[j]);
    }
  }
  // The full, rolled-out variable vector of NLopt's variables z (controls u = d z).
  const std::vector<double>& Full(const double* z) {
    double* u = &full_[nlp_->layout().control_offset];
    for (int j = 0; j < nu_; ++j) u[j] = scale_[j] * z[j];
    nlp_->RolloutStates(full_.data());
    return full_;
  }
  // The run to stop when the budget expires (polled at every evaluation).
  void set_opt(nlopt_opt opt) { opt_ = opt; }
  bool budget_hit() const { return budget_hit_; }

  // Evaluates at u; refreshes S when the point changed.
  bool Evaluate(const double* u) {
    if (opt_ != nullptr && budget_->Expired()) {
      budget_hit_ = true;
      nlopt_force_stop(opt_);
    }
    const int before = nlp_->evaluations();
    const bool ok = nlp_->Evaluate(Full(u).data());
    if (ok && (nlp_->evaluations() != before || sensitivity_.empty())) {
      nlp_->StateSensitivity(&sensitivity_);
    }
    return ok;
  }

  double Objective(const double* z, double* grad) {
    if (!Evaluate(z)) return HUGE_VAL;
    if (grad) {
      ReducedGradient(nlp_->gradient().data(), grad);
      ToScaled(grad);
    }
    return nlp_->objective();
  }

  // Inequalities c(z) <= 0, dense row-major Jacobian (in z).
  void Rows(double* result, const double* z, double* grad) {
    const bool ok = Evaluate(z);
    RowsInControls(ok, result, grad);
    if (grad) {
      for (int i = 0; i < num_ineq(); ++i) ToScaled(grad + static_cast<size_t>(i) * nu_);
    }
  }

  // P(z) = J + rho/2 sum e^2 over the inequalities (e = max(0, c)).
  double Penalty(const double* z, double* grad, double rho) {
    if (!Evaluate(z)) return HUGE_VAL;
    values_.resize(num_ineq());
    jac_.resize(static_cast<size_t>(num_ineq()) * nu_);
    RowsInControls(true, values_.data(), grad ? jac_.data() : nullptr);
    double p = nlp_->objective();
    if (grad) ReducedGradient(nlp_->gradient().data(), grad);
    for (int i = 0; i < num_ineq(); ++i) {
      const double e = std::max(0.0, values_[i]);
      p += 0.5 * rho * e * e;
      if (grad && e > 0.0) {
        for (int j = 0; j < nu_; ++j) grad[j] += rho * e * jac_[static_cast<size_t>(i) * nu_ + j];
      }
    }
    if (grad) ToScaled(grad);
    return p;
  }

 private:
  struct Row {
    int index;
    bool upper;
  };
  // A gradient in u to one in z: dF/dz_j = d_j dF/du_j.
  void ToScaled(double* grad) const {
    for (int j = 0; j < nu_; ++j) grad[j] *= scale_[j];
  }
  // The inequalities at the evaluated point and their gradients in u.
  void RowsInControls(bool ok, double* result, double* grad) {
    if (grad) std::fill(grad, grad + static_cast<size_t>(num_ineq()) * nu_, 0.0);
    const auto& g = nlp_->constraints();
    int i = 0;
    for (const Row& row : rows_) {
      const int r = row.index;
      const double bound = row.upper ? nlp_->constraint_upper()[r] : nlp_->constraint_lower()[r];
      result[i] = !ok ? HUGE_VAL : (row.upper ? g[r] - bound : bound - g[r]);
      if (grad && ok) {
        double* out = grad + static_cast<size_t>(i) * nu_;
        const double sign = row.upper ? 1.0 : -1.0;
        for (int e : entries_of_row_[r])
          AddColumn(nlp_->jacobian_cols()[e], sign * nlp_->jacobian_values()[e], out);
      }
      ++i;
    }
    for (const Row& row : state_rows_) {
      const int v = row.index;
      const double bound = row.upper ? nlp_->variable_upper()[v] : nlp_->variable_lower()[v];
      result[i] = row.upper ? full_[v] - bound : bound - full_[v];
      if (grad && ok) AddColumn(v, row.upper ? 1.0 : -1.0, grad + static_cast<size_t>(i) * nu_);
      ++i;
    }
  }

  // out += value * d(variable col)/du.
  void AddColumn(int col, double value, double* out) const {
    const int j = full_to_free_[col];
    if (j >= 0) {
      out[j] += value;
      return;
    }
    const double* s = &sensitivity_[static_cast<size_t>(col) * nu_];
    for (int c = 0; c < nu_; ++c) out[c] += value * s[c];
  }
  void ReducedGradient(const double* full_grad, double* grad) const {
    std::fill(grad, grad + nu_, 0.0);
    for (int i = 0; i < nlp_->num_variables(); ++i) {
      if (full_grad[i] != 0.0) AddColumn(i, full_grad[i], grad);
    }
  }

  TrajectoryNlp* nlp_;
  const RefineBudget* budget_;
  nlopt_opt opt_ = nullptr;
  bool budget_hit_ = false;
  std::vector<double> full_;
  int nu_ = 0;
  std::vector<int> full_to_free_;
  std::vector<Row> rows_, state_rows_;
  std::vector<std::vector<int>> entries_of_row_;
  std::vector<double> sensitivity_, values_, jac_;
  std::vector<double> scale_;  // d: u = d z
};

struct PenaltyData {
  CondensedProblem* problem;
  double rho;
};

double ObjectiveCallback(unsigned, const double* x, double* grad, void* data) {
  return static_cast<CondensedProblem*>(data)->Objective(x, grad);
}
void InequalityCallback(unsigned, double* result, unsigned, const double* x, double* grad,
                        void* data) {
  static_cast<CondensedProblem*>(data)->Rows(result, x, grad);
}
double PenaltyCallback(unsigned, const double* x, double* grad, void* data) {
  auto* d = static_cast<PenaltyData*>(data);
  return d->problem->Penalty(x, grad, d->rho);
}

NlpSolveOutcome::End EndOf(nlopt_result r, bool budget_hit) {
  if (budget_hit) return NlpSolveOutcome::End::kBudget;
  switch (r) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      return NlpSolveOutcome::End::kConverged;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      return NlpSolveOutcome::End::kBudget;
    case NLOPT_ROUNDOFF_LIMITED:
      return NlpSolveOutcome::End::kAcceptable;
    default:
      return NlpSolveOutcome::End::kFailed;
  }
}

// One NLopt run of `algorithm` from x, stopped by the problem's budget; returns NLopt's code.
nlopt_result RunNlopt(nlopt_algorithm algorithm, CondensedProblem* problem, nlopt_func objective,
                      void* objective_data, bool with_rows, const NloptRefinerOptions& o,
                      int max_eval, std::vector<double>* x) {
  std::vector<double> lo, hi, x0;
  problem->Bounds(&lo, &hi, &x0);
  nlopt_opt opt = nlopt_create(algorithm, problem->n());
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, objective, objective_data);
  if (with_rows) {
    const double tol = 0.1 * o.nlp.feasibility_tol;
    std::vector<double> ineq_tol(problem->num_ineq(), tol);
    nlopt_add_inequality_mconstraint(opt, problem->num_ineq(), InequalityCallback, problem,
                                     ineq_tol.data());
  }
  nlopt_set_ftol_rel(opt, o.ftol_rel);
  nlopt_set_xtol_rel(opt, o.xtol_rel);
  nlopt_set_ftol_abs(opt, o.ftol_abs);
  nlopt_set_maxeval(opt, std::max(1, max_eval));
  for (size_t j = 0; j < x->size(); ++j) (*x)[j] = std::clamp((*x)[j], lo[j], hi[j]);
  double f = 0.0;
  problem->set_opt(opt);
  const nlopt_result r = nlopt_optimize(opt, x->data(), &f);
  problem->set_opt(nullptr);
  nlopt_destroy(opt);
  return r;
}

const char* ResultName(nlopt_result r) {
  const char* name = nlopt_result_to_string(r);
  return name ? name : "NLOPT_UNKNOWN";
}

}  // namespace

bool NloptRefinerOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!nlp.IsValid(error)) return false;
  if (algorithm != "slsqp" && algorithm != "lbfgs_penalty") {
    return fail("algorithm must be slsqp or lbfgs_penalty, not '" + algorithm + "'");
  }
  if (max_eval < 1) return fail("max_eval must be >= 1");
  if (!(max_time_ms > 0.0)) return fail("max_time_ms must be > 0");
  if (budget_clock != "none" && budget_clock != "wall" && budget_clock != "thread_cpu") {
    return fail("budget_clock must be none, wall or thread_cpu, not '" + budget_clock + "'");
  }
  if (!(ftol_rel >= 0.0 && xtol_rel >= 0.0 && ftol_abs >= 0.0)) {
    return fail("ftol_rel, xtol_rel and ftol_abs must be >= 0");
  }
  if (!(penalty_initial > 0.0 && penalty_growth >= 1.0) || penalty_rounds < 1) {
    return fail("need penalty_initial > 0, penalty_growth >= 1, penalty_rounds >= 1");
  }
  return true;
}

NloptRefiner::NloptRefiner(const NloptRefinerOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("nlopt refiner: " + error);
}

NlpSolveOutcome NloptRefiner::Solve(TrajectoryNlp* nlp, const RefineBudget& budget) const {
  CondensedProblem problem(nlp, &budget);
  if (options_.scale_controls) problem.ScaleByCurvature();
  std::vector<double> lo, hi, x;
  problem.Bounds(&lo, &hi, &x);
  nlopt_result code = NLOPT_FAILURE;
  if (options_.algorithm == "slsqp") {
    code = RunNlopt(NLOPT_LD_SLSQP, &problem, ObjectiveCallback, &problem, true, options_,
                    options_.max_eval, &x);
  } else {
    PenaltyData data{&problem, options_.penalty_initial};
    const int per_round = std::max(1, options_.max_eval / options_.penalty_rounds);
    for (int round = 0; round < options_.penalty_rounds; ++round) {
      code = RunNlopt(NLOPT_LD_LBFGS, &problem, PenaltyCallback, &data, false, options_, per_round,
                      &x);
      const bool failed = code < 0 && code != NLOPT_ROUNDOFF_LIMITED;
      if (problem.budget_hit() || failed || budget.Expired()) break;
      data.rho *= options_.penalty_growth;
    }
  }
  NlpSolveOutcome outcome;
  outcome.end = EndOf(code, problem.budget_hit());
  outcome.solver_status = ResultName(code);
  outcome.x = problem.Full(x.data());
  outcome.iterations = nlp->evaluations();
  return outcome;
}

RefineResult NloptRefiner::Refine(const RefineRequest& request) {
  return RunNlpRefine(
      request, name(), options_.nlp, "max_eval " + std::to_string(options_.max_eval),
      StringToBudgetClock(options_.budget_clock), options_.max_time_ms,
      [this](TrajectoryNlp* nlp, const RefineBudget& budget) { return Solve(nlp, budget); });
}

}  // namespace g2dp
