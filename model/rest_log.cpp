// Reading a rest-pose log (model/rest_log.hpp): header, rows, poses, rest checks.
#include "model/rest_log.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>

#include "model/input_error.hpp"
#include "model/input_file.hpp"
#include "model/text_format.hpp"

namespace ejtune {
namespace {

// Where each named column sits in a row (-1: absent).
struct Columns {
  std::vector<int> q, theta, u, dq, dtheta;
  int pose = -1;
  int count = 0;  // cells per row
};

struct Sample {
  int line = 0;
  std::string pose;
  Eigen::VectorXd q, theta, u, dq, dtheta;  // dq, dtheta empty without velocity columns
};

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

bool skipped(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t[0] == '#';
}

// "q3" → ("q", 3); a name without a trailing number → (name, 0).
std::pair<std::string, int> splitName(const std::string& name) {
  size_t digits = name.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(name[digits - 1]))) --digits;
  if (digits == name.size() || digits == 0 || name.size() - digits > 3) return {name, 0};
  return {name.substr(0, digits), std::stoi(name.substr(digits))};
}

// Puts column `index` named `name` into the map; false when the name is not one of ours.
bool placeColumn(Columns& c, const std::string& name, int index, int dof, const std::string& path, int line) {
  if (name == "pose" || name == "time") {
    if (name == "pose") {
      if (c.pose >= 0) throw InputError(path, line, name, "column 'pose' appears twice");
      c.pose = index;
    }
    return true;
  }
  const auto [stem, joint] = splitName(name);
  std::vector<int>* slot = stem == "q" ? &c.q : stem == "theta" ? &c.theta : stem == "u" ? &c.u
                         : stem == "dq" ? &c.dq : stem == "dtheta" ? &c.dtheta : nullptr;
  if (!slot || joint < 1 || joint > dof) return false;
  if (slot->empty()) slot->assign(dof, -1);
  if ((*slot)[joint - 1] >= 0) throw InputError(path, line, name, "column '" + name + "' appears twice");
  (*slot)[joint - 1] = index;
  return true;
}

// Every joint of a column family present, or none of it (velocities) / all of it (q, θ, u).
void requireFamily(const std::vector<int>& slot, const std::string& stem, int dof, bool required,
                   const std::string& path, int line) {
  if (slot.empty() && !required) return;
  for (int j = 0; j < dof; ++j)
    if (slot.empty() || slot[j] < 0) {
      const std::string name = stem + std::to_string(j + 1);
      throw InputError(path, line, name, "the header has no column '" + name + "' (an " + std::to_string(dof) +
                                             "-joint arm needs " + stem + "1.." + stem + std::to_string(dof) + ")");
    }
}

Columns readHeader(const std::string& text, const std::string& path, int line, int dof) {
  Columns c;
  const auto names = splitCells(text);
  c.count = static_cast<int>(names.size());
  for (int i = 0; i < c.count; ++i)
    if (!placeColumn(c, names[i], i, dof, path, line))
      throw InputError(path, line, names[i].empty() ? "column " + std::to_string(i + 1) : names[i],
                       "unknown column '" + names[i] + "': the header names q1..q" + std::to_string(dof) + ", theta1..theta" +
                           std::to_string(dof) + ", u1..u" + std::to_string(dof) +
                           " and optionally pose, time, dq1.., dtheta1..");
  requireFamily(c.q, "q", dof, true, path, line);
  requireFamily(c.theta, "theta", dof, true, path, line);
  requireFamily(c.u, "u", dof, true, path, line);
  requireFamily(c.dq, "dq", dof, false, path, line);
  requireFamily(c.dtheta, "dtheta", dof, false, path, line);
  return c;
}

double cellNumber(const std::string& cell, const std::string& column, const std::string& path, int line) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size())
    throw InputError(path, line, column, "'" + cell + "' is not a number");
  if (!std::isfinite(x)) throw InputError(path, line, column, "must be finite, not '" + cell + "'");
  return x;
}

Eigen::VectorXd readFamily(const std::vector<std::string>& cells, const std::vector<int>& slot, const std::string& stem,
                           const std::string& path, int line) {
  Eigen::VectorXd v(slot.size());
  for (size_t j = 0; j < slot.size(); ++j) v[j] = cellNumber(cells[slot[j]], stem + std::to_string(j + 1), path, line);
  return v;
}

Sample readRow(const std::string& text, const Columns& c, const std::string& path, int line) {
  const auto cells = splitCells(text);
  if (static_cast<int>(cells.size()) != c.count)
    throw InputError(path, line, "", "the row has " + std::to_string(cells.size()) + " cells, the header " +
                                         std::to_string(c.count));
  Sample s;
  s.line = line;
  s.pose = c.pose >= 0 ? cells[c.pose] : std::to_string(line);
  if (c.pose >= 0 && s.pose.empty()) throw InputError(path, line, "pose", "the pose label is empty");
  s.q = readFamily(cells, c.q, "q", path, line);
  s.theta = readFamily(cells, c.theta, "theta", path, line);
  s.u = readFamily(cells, c.u, "u", path, line);
  if (!c.dq.empty()) s.dq = readFamily(cells, c.dq, "dq", path, line);
  if (!c.dtheta.empty()) s.dtheta = readFamily(cells, c.dtheta, "dtheta", path, line);
  return s;
}

// A sample that moves: the first joint whose speed passes the rule.
void checkSpeeds(const Sample& s, const RestRules& rules, const std::string& path) {
  for (const auto& [v, stem] : {std::pair{&s.dq, "dq"}, std::pair{&s.dtheta, "dtheta"}})
    for (int j = 0; j < v->size(); ++j)
      if (std::abs((*v)[j]) > rules.max_speed)
        throw InputError(path, s.line, stem + std::to_string(j + 1),
                         "the sample is not at rest: speed " + formatNumber(std::abs((*v)[j])) +
                             " rad/s is more than " + formatNumber(rules.max_speed) + " rad/s");
}

// A pose whose positions drift: the first joint whose spread passes the rule.
void checkSpread(const std::vector<const Sample*>& samples, const RestPose& pose, const RestRules& rules,
                 const std::string& path) {
  for (const auto& [member, stem] : {std::pair{&Sample::q, "q"}, std::pair{&Sample::theta, "theta"}})
    for (int j = 0; j < pose.q.size(); ++j) {
      double lo = INFINITY, hi = -INFINITY;
      int worst = samples.front()->line;
      for (const Sample* s : samples) {
        const double x = (s->*member)[j];
        if (x < lo) lo = x;
        if (x > hi) hi = x, worst = s->line;
      }
      if (hi - lo > rules.max_spread)
        throw InputError(path, worst, stem + std::to_string(j + 1),
                         "pose '" + pose.label + "' (lines " + std::to_string(pose.first_line) + "-" +
                             std::to_string(pose.last_line) + ") is not at rest: " + stem + std::to_string(j + 1) +
                             " spans " + formatNumber(hi - lo) + " rad, more than " + formatNumber(rules.max_spread) +
                             " rad");
    }
}

RestPose meanPose(const std::vector<const Sample*>& samples) {
  RestPose p;
  p.label = samples.front()->pose;
  p.samples = static_cast<int>(samples.size());
  p.first_line = samples.front()->line;
  p.last_line = samples.back()->line;
  p.q = p.theta = p.u = Eigen::VectorXd::Zero(samples.front()->q.size());
  for (const Sample* s : samples) p.q += s->q, p.theta += s->theta, p.u += s->u;
  p.q /= p.samples, p.theta /= p.samples, p.u /= p.samples;
  return p;
}

std::vector<RestPose> groupPoses(const std::vector<Sample>& samples, const RestRules& rules, const std::string& path) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Sample*>> groups;
  for (const Sample& s : samples) {
    checkSpeeds(s, rules, path);
    auto& group = groups[s.pose];
    if (group.empty()) order.push_back(s.pose);
    group.push_back(&s);
  }
  std::vector<RestPose> poses;
  for (const auto& label : order) {
    poses.push_back(meanPose(groups[label]));
    checkSpread(groups[label], poses.back(), rules, path);
  }
  return poses;
}

}  // namespace

RestLog parseRestLog(const std::string& text, const std::string& path, int dof, const RestRules& rules) {
  RestLog log;
  log.source = path;
  log.dof = dof;
  std::optional<Columns> columns;
  std::vector<Sample> samples;
  int line = 0;
  size_t start = 0;
  while (start < text.size()) {
    const size_t newline = text.find('\n', start);
    const std::string row = text.substr(start, newline == std::string::npos ? std::string::npos : newline - start);
    start = newline == std::string::npos ? text.size() : newline + 1;
    ++line;
    if (skipped(row)) continue;
    if (!columns) columns = readHeader(row, path, line, dof);
    else samples.push_back(readRow(row, *columns, path, line));
  }
  if (!columns) throw InputError(path, 0, "", "the file has no header (q1..qN, theta1..thetaN, u1..uN)");
  log.rows = static_cast<int>(samples.size());
  log.poses = groupPoses(samples, rules, path);
  if (static_cast<int>(log.poses.size()) < rules.min_poses)
    throw InputError(path, line, columns->pose >= 0 ? "pose" : "",
                     "too few rest poses: " + std::to_string(log.poses.size()) + " in the file, at least " +
                         std::to_string(rules.min_poses) + " are needed (two parameters per joint and the noise)");
  return log;
}

RestLog restLogFromSamples(const Eigen::MatrixXd& q, const Eigen::MatrixXd& theta, const Eigen::MatrixXd& u,
                           const std::vector<std::string>& pose, const std::string& source, const RestRules& rules) {
  const long rows = q.rows();
  if (theta.rows() != rows || u.rows() != rows || (!pose.empty() && static_cast<long>(pose.size()) != rows))
    throw InputError(source, 0, "", "q, theta, u (and pose) must have one row per sample, the same number each");
  const int dof = static_cast<int>(q.cols());
  if (dof < 1 || theta.cols() != dof || u.cols() != dof)
    throw InputError(source, 0, "", "q, theta and u must have one column per joint each");
  std::vector<Sample> samples;
  for (long r = 0; r < rows; ++r) {
    Sample s;
    s.line = static_cast<int>(r + 1);
    s.pose = pose.empty() ? std::to_string(r + 1) : pose[r];
    s.q = q.row(r).transpose(), s.theta = theta.row(r).transpose(), s.u = u.row(r).transpose();
    for (const auto& [v, stem] : {std::pair{&s.q, "q"}, std::pair{&s.theta, "theta"}, std::pair{&s.u, "u"}})
      for (int j = 0; j < dof; ++j)
        if (!std::isfinite((*v)[j]))
          throw InputError(source, s.line, stem + std::to_string(j + 1), "must be finite (row " + std::to_string(r + 1) + ")");
    samples.push_back(std::move(s));
  }
  RestLog log;
  log.source = source;
  log.dof = dof;
  log.rows = static_cast<int>(rows);
  log.poses = groupPoses(samples, rules, source);
  if (static_cast<int>(log.poses.size()) < rules.min_poses)
    throw InputError(source, 0, "pose", "too few rest poses: " + std::to_string(log.poses.size()) + ", at least " +
                                            std::to_string(rules.min_poses) + " are needed");
  return log;
}

RestLog readRestLog(const std::string& path, int dof, const RestRules& rules) {
  return parseRestLog(readInputFile(path, "--data", "rest-pose log"), path, dof, rules);
}

}  // namespace ejtune
