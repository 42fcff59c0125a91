// The Ipopt refiner: a TNLP adapter over TrajectoryNlp (cached per iterate, honouring new_x), a
// journal that captures the derivative checker's verdict, and the refine loop (see
// ipopt_refiner.h).
#include "refine/ipopt_refiner.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <regex>
#include <stdexcept>

#include "refine/nlp_refine.h"

namespace g2dp {
namespace {

// Debian's Ipopt uses sequential MUMPS, which is not thread-safe: one solve at a time per process,
// and no application built or destroyed (which frees its MUMPS instance) during another's solve.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

class TrajectoryTnlp : public Ipopt::TNLP {
 public:
  TrajectoryTnlp(TrajectoryNlp* nlp, const RefineBudget* budget, bool analytic_hessian)
      : nlp_(nlp), budget_(budget), analytic_hessian_(analytic_hessian) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = nlp_->num_variables();
    m = nlp_->num_constraints();
    nnz_jac_g = nlp_->jacobian_nonzeros();
    nnz_h_lag = analytic_hessian_ ? nlp_->hessian_nonzeros() : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    std::copy_n(nlp_->variable_lower().data(), n, x_l);
    std::copy_n(nlp_->variable_upper().data(), n, x_u);
    std::copy_n(nlp_->constraint_lower().data(), m, g_l);
    std::copy_n(nlp_->constraint_upper().data(), m, g_u);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x) std::copy_n(nlp_->initial_guess().data(), n, x);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& f) override {
    if (!At(x, new_x)) return false;
    f = nlp_->objective();
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad) override {
    if (!At(x, new_x)) return false;
    std::copy_n(nlp_->gradient().data(), n, grad);
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override {
    if (!At(x, new_x)) return false;
    std::copy_n(nlp_->constraints().data(), m, g);
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index nele,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (!values) {
      std::copy_n(nlp_->jacobian_rows().data(), nele, rows);
      std::copy_n(nlp_->jacobian_cols().data(), nele, cols);
      return true;
    }
    if (!At(x, new_x)) return false;
    std::copy_n(nlp_->jacobian_values().data(), nele, values);
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (!analytic_hessian_) return false;
    if (!values) {
      std::copy_n(nlp_->hessian_rows().data(), nele, rows);
      std::copy_n(nlp_->hessian_cols().data(), nele, cols);
      return true;
    }
    nlp_->EvaluateHessian(x, obj_factor, lambda, values);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (x) final_x_.assign(x, x + n);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (budget_->Expired()) {
      time_budget_hit_ = true;
      return false;
    }
    return true;
  }

  const std::vector<double>& final_x() const { return final_x_; }
  int iterations() const { return iterations_; }
  bool time_budget_hit() const { return time_budget_hit_; }

 private:
  bool At(const Ipopt::Number* x, bool new_x) {
    return new_x ? nlp_->EvaluateNew(x) : nlp_->Evaluate(x);
  }

  TrajectoryNlp* nlp_;
  const RefineBudget* budget_;
  bool analytic_hessian_;
  std::vector<double> final_x_;
  int iterations_ = 0;
  bool time_budget_hit_ = false;
};

// Keeps the text Ipopt prints on J_NLP up to J_WARNING (where the derivative checker reports).
class CaptureJournal : public Ipopt::Journal {
 public:
  CaptureJournal() : Ipopt::Journal("g2dp_capture", Ipopt::J_NONE) {
    SetAllPrintLevels(Ipopt::J_NONE);
    SetPrintLevel(Ipopt::J_NLP, Ipopt::J_WARNING);
  }
  void Clear() { text_.clear(); }
  // Errors reported by the derivative checker in the captured text, -1 when it did not run.
  int DerivativeErrors() const {
    std::smatch match;
    if (std::regex_search(text_, match, std::regex("Derivative checker detected ([0-9]+)"))) {
      return std::stoi(match[1]);
    }
    return text_.find("No errors detected by derivative checker") != std::string::npos ? 0 : -1;
  }

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    text_ += str;
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list ap) override {
    char buffer[1024];
    std::vsnprintf(buffer, sizeof(buffer), format, ap);
    text_ += buffer;
  }
  void FlushBufferImpl() override {}

 private:
  std::string text_;
};

NlpSolveOutcome::End EndOf(Ipopt::ApplicationReturnStatus status, bool time_budget_hit) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return NlpSolveOutcome::End::kConverged;
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found:
      return NlpSolveOutcome::End::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return NlpSolveOutcome::End::kBudget;
    case Ipopt::User_Requested_Stop:
      return time_budget_hit ? NlpSolveOutcome::End::kBudget : NlpSolveOutcome::End::kFailed;
    default:
      return NlpSolveOutcome::End::kFailed;
  }
}

const char* StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return "Ipopt_Error";
  }
}

}  // namespace

bool IpoptRefinerOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!nlp.IsValid(error)) return false;
  if (max_iter < 0) return fail("max_iter must be >= 0");
  if (!(max_time_ms > 0.0)) return fail("max_time_ms must be > 0");
  if (budget_clock != "none" && budget_clock != "wall" && budget_clock != "thread_cpu") {
    return fail("budget_clock must be none, wall or thread_cpu, not '" + budget_clock + "'");
  }
  if (!(tol > 0.0 && acceptable_tol >= tol)) return fail("need 0 < tol <= acceptable_tol");
  if (limited_memory_history < 1) return fail("limited_memory_history must be >= 1");
  if (hessian != "analytic" && hessian != "limited-memory") {
    return fail("hessian must be analytic or limited-memory, not '" + hessian + "'");
  }
  if (!(mu_init > 0.0 && bound_push > 0.0)) return fail("mu_init and bound_push must be > 0");
  if (mu_strategy != "adaptive" && mu_strategy != "monotone") {
    return fail("mu_strategy must be adaptive or monotone, not '" + mu_strategy + "'");
  }
  if (derivative_test != "none" && derivative_test != "first-order") {
    return fail(
        "derivative_test must be none or first-order (energy terms have no Hessian), not '" +
        derivative_test + "'");
  }
  if (print_level < 0 || print_level > 12) return fail("print_level must be in 0..12");
  if (mumps_mem_percent < 0) return fail("mumps_mem_percent must be >= 0");
  if (mumps_scaling != 0 && mumps_scaling != 77 && (mumps_scaling < -2 || mumps_scaling > 8)) {
    return fail("mumps_scaling must be in -2..8 or 77, got " + std::to_string(mumps_scaling));
  }
  if (mumps_pivot_order < 0 || mumps_pivot_order > 7) {
    return fail("mumps_pivot_order must be in 0..7, got " + std::to_string(mumps_pivot_order));
  }
  if (min_refinement_steps < 0) return fail("min_refinement_steps must be >= 0");
  return true;
}

class IpoptRefiner::Impl {
 public:
  explicit Impl(const IpoptRefinerOptions& o) : analytic_(o.hessian == "analytic") {
    std::lock_guard<std::mutex> lock(IpoptMutex());
    app_ = IpoptApplicationFactory();
    Ipopt::SmartPtr<Ipopt::OptionsList> options = app_->Options();
    options->SetIntegerValue("print_level", o.print_level);
    options->SetStringValue("sb", "yes");  // no banner
    options->SetIntegerValue("max_iter", o.max_iter);
    // The time budget is ours (RefineBudget, polled per iteration): Ipopt 3.11's max_cpu_time
    // counts the CPU of every thread of the process, which would cut solves short under
    // `simulate --threads N`. A generous backstop only, and none without a time budget (Ipopt's
    // default, 1e6 s), so that max_iter alone decides there.
    if (o.budget_clock != "none") {
      options->SetNumericValue("max_cpu_time", std::max(1.0, 100.0 * o.max_time_ms / 1000.0));
    }
    options->SetNumericValue("tol", o.tol);
    options->SetNumericValue("acceptable_tol", o.acceptable_tol);
    options->SetNumericValue("constr_viol_tol", 0.1 * o.nlp.feasibility_tol);
    options->SetNumericValue("acceptable_constr_viol_tol", 0.5 * o.nlp.feasibility_tol);
    options->SetStringValue("hessian_approximation", analytic_ ? "exact" : "limited-memory");
    options->SetNumericValue("mu_init", o.mu_init);
    options->SetNumericValue("bound_push", o.bound_push);
    options->SetNumericValue("bound_frac", o.bound_push);
    options->SetIntegerValue("limited_memory_max_history", o.limited_memory_history);
    options->SetStringValue("mu_strategy", o.mu_strategy);
    options->SetStringValue("linear_solver", o.linear_solver);
    if (o.linear_solver == "mumps") {
      options->SetIntegerValue("mumps_mem_percent", o.mumps_mem_percent);
      options->SetIntegerValue("mumps_scaling", o.mumps_scaling);
      options->SetIntegerValue("mumps_pivot_order", o.mumps_pivot_order);
    }
    options->SetIntegerValue("min_refinement_steps", o.min_refinement_steps);
    options->SetStringValue("derivative_test", o.derivative_test);
    options->SetNumericValue("derivative_test_tol", o.derivative_test_tol);
    options->SetNumericValue("derivative_test_perturbation", o.derivative_test_perturbation);
    // An empty file name: Ipopt would otherwise read ./ipopt.opt wherever the simulation runs.
    if (app_->Initialize(std::string()) != Ipopt::Solve_Succeeded) {
      throw std::invalid_argument("ipopt refiner: Ipopt failed to initialise (check options)");
    }
    if (o.derivative_test != "none") {
      journal_ = new CaptureJournal();
      app_->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal_));
    }
  }

  // The application owns the last solve's MUMPS instance, which is freed with it.
  ~Impl() {
    std::lock_guard<std::mutex> lock(IpoptMutex());
    journal_ = nullptr;
    app_ = nullptr;
  }

  // Solves; never throws.
  NlpSolveOutcome Solve(TrajectoryNlp* nlp, const RefineBudget& budget) {
    NlpSolveOutcome outcome;
    Ipopt::SmartPtr<TrajectoryTnlp> tnlp = new TrajectoryTnlp(nlp, &budget, analytic_);
    if (Ipopt::IsValid(journal_)) journal_->Clear();
    Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
    try {
      std::lock_guard<std::mutex> lock(IpoptMutex());
      status = app_->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
    } catch (...) {
      status = Ipopt::NonIpopt_Exception_Thrown;
    }
    outcome.end = EndOf(status, tnlp->time_budget_hit());
    outcome.solver_status = StatusName(status);
    outcome.x = tnlp->final_x();
    outcome.iterations = tnlp->iterations();
    if (Ipopt::IsValid(journal_)) outcome.derivative_check_errors = journal_->DerivativeErrors();
    return outcome;
  }

 private:
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<CaptureJournal> journal_;
  bool analytic_;
};

IpoptRefiner::IpoptRefiner(const IpoptRefinerOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("ipopt refiner: " + error);
  impl_ = std::make_unique<Impl>(options_);
}

IpoptRefiner::~IpoptRefiner() = default;

RefineResult IpoptRefiner::Refine(const RefineRequest& request) {
  return RunNlpRefine(
      request, name(), options_.nlp, "max_iter " + std::to_string(options_.max_iter),
      StringToBudgetClock(options_.budget_clock), options_.max_time_ms,
      [this](TrajectoryNlp* nlp, const RefineBudget& budget) { return impl_->Solve(nlp, budget); });
}

}  // namespace g2dp
