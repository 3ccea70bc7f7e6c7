// The Ipopt plug-in (see tuner/dense_nlp.hpp for why Ipopt is loaded on demand): adapts a
// DenseNlp to Ipopt's TNLP and runs IpoptApplication on it. Built as a shared module that
// links Ipopt; it calls nothing of ejtune's but DenseNlp's virtual functions.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>

#include "tuner/dense_nlp.hpp"

namespace {

using Ipopt::Index;
using Ipopt::Number;

class Adapter final : public Ipopt::TNLP {
 public:
  Adapter(ejtune::DenseNlp& nlp, ejtune::IpoptOutcome& outcome) : nlp_(nlp), outcome_(outcome) {}

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    return nlp_.keepGoing();
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = nlp_.variables();
    m = nlp_.constraints();
    nnz_jac_g = n * m;
    nnz_h_lag = 0;  // limited-memory Hessian
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    nlp_.bounds(x_l, x_u, g_l, g_u);
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) nlp_.start(x);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& value) override { return nlp_.objective(x, value); }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override { return nlp_.gradient(x, grad); }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    nlp_.constraintValues(x, g);
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {  // dense structure, row-major
      for (Index r = 0, e = 0; r < m; ++r)
        for (Index c = 0; c < n; ++c, ++e) rows[e] = r, cols[e] = c;
      return true;
    }
    nlp_.jacobian(x, values);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    outcome_.status = statusName(status);
    outcome_.x.assign(x, x + n);
    outcome_.value = value;
  }

 private:
  static std::string statusName(Ipopt::SolverReturn s) {
    switch (s) {
      case Ipopt::SUCCESS: return "success";
      case Ipopt::MAXITER_EXCEEDED: return "maximum iterations";
      case Ipopt::CPUTIME_EXCEEDED: return "time limit";
      case Ipopt::USER_REQUESTED_STOP: return "stopped (interrupted)";
      case Ipopt::STOP_AT_TINY_STEP: return "tiny step";
      case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "acceptable point";
      case Ipopt::LOCAL_INFEASIBILITY: return "locally infeasible";
      case Ipopt::RESTORATION_FAILURE: return "restoration failure";
      case Ipopt::ERROR_IN_STEP_COMPUTATION: return "error in step computation";
      default: return "status " + std::to_string(static_cast<int>(s));
    }
  }
  ejtune::DenseNlp& nlp_;
  ejtune::IpoptOutcome& outcome_;
};

}  // namespace

extern "C" int ejtune_ipopt_solve_version() { return ejtune::kIpoptPluginVersion; }

namespace {

void solve(ejtune::DenseNlp& nlp, const ejtune::IpoptSettings& settings, ejtune::IpoptOutcome& outcome) {
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(nlp, outcome);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  // Nothing may reach stdout (SPEC §8): Debian's Ipopt 3.11 prints its banner unless sb = yes.
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetIntegerValue("max_iter", settings.max_iterations);
  app->Options()->SetNumericValue("tol", settings.tolerance);
  app->Options()->SetNumericValue("acceptable_tol", settings.acceptable_tolerance);
  app->Options()->SetNumericValue("max_cpu_time", settings.max_cpu_seconds);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    outcome.status = "initialization failed";
    return;
  }
  outcome.initialized = true;
  app->OptimizeTNLP(adapter);
  if (outcome.status.empty()) outcome.status = "no final point";
}

}  // namespace

extern "C" void ejtune_ipopt_solve(ejtune::DenseNlp& nlp, const ejtune::IpoptSettings& settings,
                                   ejtune::IpoptOutcome& outcome) {
  outcome = {};
  try {  // no exception may leave the plug-in (model/plugin.hpp)
    solve(nlp, settings, outcome);
  } catch (const std::exception& e) {
    outcome.x.clear();
    outcome.status = std::string("Ipopt failed: ") + e.what();
  } catch (...) {
    outcome.x.clear();
    outcome.status = "Ipopt failed";
  }
}
