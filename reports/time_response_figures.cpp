#include "reports/time_response_figures.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <sstream>

#include "model/text_format.hpp"

namespace ejtune {
namespace {

// Columns as text, 7 significant digits (far below what a figure resolves).
class Table {
 public:
  explicit Table(const std::string& header) { text_ << "# " << header << "\n"; }
  void row(std::initializer_list<double> first, const Eigen::VectorXd& rest = {}) {
    bool lead = true;
    for (double v : first) put(v, lead);
    for (int i = 0; i < rest.size(); ++i) put(rest[i], lead);
    text_ << "\n";
  }
  void row(double t, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    bool lead = true;
    put(t, lead);
    for (int i = 0; i < a.size(); ++i) put(a[i], lead);
    for (int i = 0; i < b.size(); ++i) put(b[i], lead);
    text_ << "\n";
  }
  void block(const std::string& header) { text_ << "\n\n# " << header << "\n"; }
  std::string str() const { return text_.str(); }

 private:
  void put(double v, bool& lead) {
    char buf[32];
    std::snprintf(buf, sizeof buf, lead ? "%.7g" : "\t%.7g", v);
    text_ << buf;
    lead = false;
  }
  std::ostringstream text_;
};

std::string joinedNames(const char* stem, int n) {
  std::string s;
  for (int i = 1; i <= n; ++i) s += std::string(i > 1 ? " " : "") + stem + std::to_string(i);
  return s;
}

// Dashed vertical lines at the updates, so that every figure shows where iterations end.
std::string updateMarks(const SimulationResult& run) {
  std::string s;
  for (const auto& u : run.updates) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "set arrow from %.9g, graph 0 to %.9g, graph 1 nohead dt 3 lc rgb '#999999' lw 1 back\n", u.time,
                  u.time);
    s += buf;
  }
  return s;
}

// One curve per joint, each in its joint's colour (lt i): columns first_column.. of `file`, of its
// data block `block` when given, drawn `with style` and the extra gnuplot options.
std::string jointCurves(const std::string& file, int n, std::optional<int> block, int first_column,
                        const std::string& style, const std::string& extra, const std::string& title_format) {
  return "for [i=1:" + std::to_string(n) + "] '" + file + "'" + (block ? " index " + std::to_string(*block) : "") +
         " using 1:(column(i+" + std::to_string(first_column - 1) + ")) with " + style + " lt i " +
         (extra.empty() ? "" : extra + " ") + "title sprintf('" + title_format + "', i)";
}

std::string plotJoints(const std::string& file, int n, int first_column, const std::string& title_format) {
  return "plot " + jointCurves(file, n, std::nullopt, first_column, "lines", "", title_format);
}

// Where the figures end: the end of the run, or where its fast-forward began. The rest is
// constant, and drawn to its end (1e8 s, say) it would squeeze the run into the first pixel.
double drawnUntil(const SimulationResult& run) { return run.fast_forward ? run.fast_forward->from : run.final_time; }

// The samples of a series up to `end` (the series is in time order).
size_t samplesUntil(const TimeSeries& series, double end) {
  return static_cast<size_t>(std::upper_bound(series.time.begin(), series.time.end(), end) - series.time.begin());
}

// What a caption adds for a fast-forwarded run: where the figure ends, and why.
std::string restNote(const SimulationResult& run) {
  if (!run.fast_forward) return "";
  const FastForward& f = *run.fast_forward;
  return " From t = " + formatNumber(f.from, 6) + " s the run sat at its fixed point: the remaining " +
         formatNumber(run.final_time - f.from, 10) + " s (" + std::to_string(f.updates) +
         " more updates) are constant and not drawn.";
}

// u_i (or θ_{d,i}) is held from one update to the next: rows (t, value) with the first at
// t = 0 and a last one where the figure ends, for `with steps`.
template <class Get>
std::string stairs(const SimulationResult& run, const Eigen::VectorXd& start, const std::string& header, Get get) {
  Table t(header);
  t.row({0.0}, start);
  for (const auto& u : run.updates) t.row({u.time}, get(u));
  t.row({drawnUntil(run)}, run.updates.empty() ? start : get(run.updates.back()));
  return t.str();
}

}  // namespace

std::vector<Figure> timeResponseFigures(const std::string& prefix, const TimeResponse& input) {
  const SimulationResult& run = *input.run;
  const TimeSeries& series = run.series;
  const int n = series.dof;
  const Eigen::VectorXd& qd = input.q_desired;
  std::vector<Figure> figures;
  const std::string marks = updateMarks(run);
  const double end = drawnUntil(run);
  const size_t drawn = samplesUntil(series, end);
  const std::string rest = restNote(run);

  {  // joint errors (seed Figures 5, 8, 11, 17, 20)
    Figure f;
    f.name = prefix + "-errors";
    f.caption = input.label + ": joint errors q_d,i − q_i over time; dashed lines mark the updates." + rest;
    Table t("t [s]  " + joinedNames("e", n) + "   (e_i = q_d,i - q_i [rad])");
    for (size_t k = 0; k < drawn; ++k) t.row({series.time[k]}, qd - series.state[k].head(n));
    f.data = {{f.name + ".dat", t.str()}};
    f.body = "set title " + gnuplotQuote(input.label + ": joint errors") +
             "\nset xlabel 't [s]'\nset ylabel 'q_{d,i} − q_i [rad]'\n" + marks + plotJoints(f.name + ".dat", n, 2, "joint %d") + "\n";
    figures.push_back(std::move(f));
  }
  {  // θ and δ (seed Figures 6, 9, 12, 18, 21)
    Figure f;
    f.name = prefix + "-theta-delta";
    f.caption = input.label + ": motor positions θ_i (top) and joint deflections δ_i = θ_i − q_i (bottom)." + rest;
    f.height = 720;
    Table t("t [s]  " + joinedNames("theta", n) + "  " + joinedNames("delta", n) + "   [rad]");
    for (size_t k = 0; k < drawn; ++k) {
      const Eigen::VectorXd q = series.state[k].head(n), theta = series.state[k].segment(n, n);
      t.row(series.time[k], theta, theta - q);
    }
    f.data = {{f.name + ".dat", t.str()}};
    const std::string file = f.name + ".dat";
    f.body = "set multiplot layout 2,1 title " + gnuplotQuote(input.label + ": θ and δ") + "\n" + marks +
             "set ylabel 'θ_i [rad]'\n" + plotJoints(file, n, 2, "θ_{%d}") + "\n" +
             "set xlabel 't [s]'\nset ylabel 'δ_i = θ_i − q_i [rad]'\n" + plotJoints(file, n, 2 + n, "δ_{%d}") +
             "\nunset multiplot\n";
    figures.push_back(std::move(f));
  }
  {  // applied torques (seed Figures 7, 10, 13, 19, 22)
    Figure f;
    f.name = prefix + "-torques";
    f.caption = input.label + ": applied motor torques u_i(t); the steps at the updates are the jumps of θ_d and u_i." + rest;
    Table t("t [s]  " + joinedNames("u", n) + "   [Nm]");
    for (size_t k = 0; k < drawn; ++k) t.row({series.time[k]}, series.torque[k]);
    f.data = {{f.name + ".dat", t.str()}};
    f.body = "set title " + gnuplotQuote(input.label + ": applied torques") +
             "\nset xlabel 't [s]'\nset ylabel 'u_i [Nm]'\n" + marks + plotJoints(f.name + ".dat", n, 2, "u_{%d}") + "\n";
    figures.push_back(std::move(f));
  }
  const bool learns = !run.updates.empty() && run.updates.front().u.size() == n;
  if (learns) {
    {  // learned u_i against g(q_d) (seed Figure 14)
      Figure f;
      f.name = prefix + "-learned-u";
      f.caption = input.label + ": the learned feed-forward u_i (steps) against the gravity torque g_i(q_d) it should reach (dashed)." + rest;
      std::string data = stairs(run, Eigen::VectorXd::Zero(n), "t [s]  " + joinedNames("u", n) + "   learned feed-forward [Nm]",
                                [](const UpdateRecord& u) { return u.u; });
      Table g("t [s]  " + joinedNames("g", n) + "   g(q_d) [Nm]");
      g.row({0.0}, input.gravity_at_target);
      g.row({end}, input.gravity_at_target);
      data += "\n\n" + g.str();
      f.data = {{f.name + ".dat", data}};
      const std::string file = f.name + ".dat";
      f.body = "set title " + gnuplotQuote(input.label + ": learned u_i vs g(q_d)") +
               "\nset xlabel 't [s]'\nset ylabel 'torque [Nm]'\n" + marks + "plot " +
               jointCurves(file, n, 0, 2, "steps", "", "u_{%d}") + ", " +
               jointCurves(file, n, 1, 2, "lines", "dt 2 lw 1.5", "g_{%d}(q_d)") + "\n";
      figures.push_back(std::move(f));
    }
    {  // θ_{d,i} against q_d (seed Figure 15)
      Figure f;
      f.name = prefix + "-theta-d";
      f.caption = input.label + ": the learned motor reference θ_d,i (steps) against q_d,i (dashed) and its limit q_d,i + (K⁻¹g(q_d))_i (dotted)." + rest;
      std::string data = stairs(run, qd, "t [s]  " + joinedNames("theta_d", n) + "   learned motor reference [rad]",
                                [](const UpdateRecord& u) { return u.theta_d; });
      const Eigen::VectorXd limit = qd + input.gravity_at_target.cwiseQuotient(input.stiffness);
      Table t("t [s]  " + joinedNames("q_d", n) + "  " + joinedNames("limit", n) + "   q_d and q_d + K^-1 g(q_d) [rad]");
      t.row(0.0, qd, limit);
      t.row(end, qd, limit);
      data += "\n\n" + t.str();
      f.data = {{f.name + ".dat", data}};
      const std::string file = f.name + ".dat";
      f.body = "set title " + gnuplotQuote(input.label + ": θ_d vs q_d") +
               "\nset xlabel 't [s]'\nset ylabel 'position [rad]'\n" + marks + "plot " +
               jointCurves(file, n, 0, 2, "steps", "", "θ_{d,%d}") + ", " +
               jointCurves(file, n, 1, 2, "lines", "dt 2 lw 1.5", "q_{d,%d}") + ", " +
               jointCurves(file, n, 1, 2 + n, "lines", "dt 3 lw 1.5", "limit %d") + "\n";
      figures.push_back(std::move(f));
    }
  }
  if (input.baseline) {  // PD against the iterative scheme (seed Figure 16)
    const TimeSeries& pd = input.baseline->series;
    Figure f;
    f.name = prefix + "-pd-vs-iterative";
    f.caption = input.label + ": joint errors of the iterative scheme (solid) and of the PD with the same K_P/β and K_D and no gravity compensation (dashed); they agree until the first update." + rest;
    Table a("t [s]  " + joinedNames("e", n) + "   iterative, e_i = q_d,i - q_i [rad]");
    for (size_t k = 0; k < drawn; ++k) a.row({series.time[k]}, qd - series.state[k].head(n));
    Table b("t [s]  " + joinedNames("e", n) + "   PD without gravity compensation [rad]");
    for (size_t k = 0; k < samplesUntil(pd, end); ++k) b.row({pd.time[k]}, qd - pd.state[k].head(n));
    f.data = {{f.name + ".dat", a.str() + "\n\n" + b.str()}};
    const std::string file = f.name + ".dat";
    f.body = "set title " + gnuplotQuote(input.label + ": PD vs iterative scheme") +
             "\nset xlabel 't [s]'\nset ylabel 'q_{d,i} − q_i [rad]'\n" + marks + "plot " +
             jointCurves(file, n, 0, 2, "lines", "", "iterative %d") + ", " +
             jointCurves(file, n, 1, 2, "lines", "dt 2", "PD %d") + "\n";
    figures.push_back(std::move(f));
  }
  return figures;
}

}  // namespace ejtune
