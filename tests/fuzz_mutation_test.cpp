// A seeded mutation fuzzer for the parsers that read user input (issue 15): the arm-file loader
// (YAML, and URDF through urdfdom), the `pi` expression parser, and the command line as a whole.
// Each case mutates an input of the corpus in tests/fuzz/ and demands one of the allowed
// outcomes: a result, or an InputError (exit 2 for the command line) — never another exception,
// a crash, exit 1 or invalid JSON. The cases are a fixed, seeded sequence (the same on every
// run); EJTUNE_FUZZ_SEED and EJTUNE_FUZZ_CASES (a multiplier) run other or more cases. A failing
// input is written to the test's working directory as fuzz-failure-*.txt.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "analysis/identification.hpp"
#include "model/arm_file.hpp"
#include "model/expression.hpp"
#include "model/input_error.hpp"
#include "model/rest_log.hpp"
#include "model/urdf_chain.hpp"

namespace ejtune {
namespace {

namespace fs = std::filesystem;
const fs::path kCorpus = fs::path(EJTUNE_SOURCE_DIR) / "tests" / "fuzz";

std::uint64_t fuzzSeed() {
  const char* s = std::getenv("EJTUNE_FUZZ_SEED");
  return s ? std::strtoull(s, nullptr, 10) : 20261216;
}
int scaled(int cases) {
  const char* s = std::getenv("EJTUNE_FUZZ_CASES");
  return s ? cases * std::max(1, std::atoi(s)) : cases;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Tokens a hostile user (or a typo) puts into YAML, XML and expressions.
const std::vector<std::string> kTokens = {
    "[", "]", "{", "}", ":", ": ", "-", "- ", ",", "\n", "  ", "\t", "#", "&a ", "*a", "!!binary ", "!!map ", "~",
    "null", "nan", ".nan", ".inf", "-.inf", "1e308", "-1e308", "1e-320", "0", "-0", "1e12", "pi", "(", ")", "*",
    "/", "+", "'", "\"", "\\", "<", ">", "</", "/>", "<link>", "<joint>", "&amp;", "<!--", "-->", "\xff\xfe",
    "\xc3\x28", "\xe2\x82", "\0", "%YAML 1.2\n", "---\n", "...\n", "? ", "|\n", ">\n", "<<: *a\n",
    "stiffness", "rotor_inertia", "links", "joints", "mass", "length", "name", "kind", "urdf", "limits"};

// One random edit: flip, insert, delete, duplicate or insert a token; sometimes a deep nest.
void mutate(std::string& text, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const std::size_t at = pick(text.size() + 1);
  switch (rng() % 8) {
    case 0:
      if (!text.empty()) text[pick(text.size())] ^= static_cast<char>(1u << (rng() % 8));
      break;
    case 1: text.insert(at, 1, static_cast<char>(rng() % 256)); break;
    case 2: text.erase(at, 1 + pick(16)); break;
    case 3: {
      const std::size_t from = pick(text.size() + 1);
      text.insert(at, text.substr(from, 1 + pick(64)));
      break;
    }
    case 4:
    case 5: text.insert(at, kTokens[pick(kTokens.size())]); break;
    case 6: {  // nesting: what overflows a recursive parser's stack
      const std::string open[] = {"[", "{a: ", "(", "-", "<a>"};
      const std::string& o = open[pick(5)];
      std::string nest;
      const std::size_t depth = 50 + pick(20000);
      for (std::size_t k = 0; k < depth; ++k) nest += o;
      text.insert(at, nest);
      break;
    }
    default: {  // a line replaced by a token
      const std::size_t start = text.rfind('\n', at == 0 ? 0 : at - 1);
      const std::size_t end = text.find('\n', at);
      const std::size_t s = start == std::string::npos ? 0 : start + 1;
      text.replace(s, (end == std::string::npos ? text.size() : end) - s, kTokens[pick(kTokens.size())]);
    }
  }
}

std::string mutated(const std::string& seed, std::mt19937_64& rng) {
  std::string text = seed;
  const int edits = 1 + static_cast<int>(rng() % 6);
  for (int k = 0; k < edits; ++k) mutate(text, rng);
  return text;
}

void keepFailure(const std::string& kind, int index, const std::string& text) {
  std::ofstream("fuzz-failure-" + kind + "-" + std::to_string(index) + ".txt", std::ios::binary) << text;
}

std::vector<std::string> corpus(const fs::path& dir, const std::string& ext) {
  std::vector<std::string> texts;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) texts.push_back(readText(e.path()));
  std::sort(texts.begin(), texts.end());  // directory order is not reproducible
  return texts;
}

TEST(FuzzMutation, ArmFileLoaderAcceptsOrRaisesInputError) {
  const auto seeds = corpus(kCorpus / "arms", ".yaml");
  ASSERT_GE(seeds.size(), 3u);
  std::mt19937_64 rng(fuzzSeed());
  const int cases = scaled(3000);
  int accepted = 0, refused = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < cases; ++k) {
    const std::string text = mutated(seeds[rng() % seeds.size()], rng);
    try {
      const Arm arm = parseArmYaml(text, "fuzz.yaml");
      EXPECT_GE(arm.dof(), 1);
      ++accepted;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("fuzz.yaml"), std::string::npos) << e.what();
      ++refused;
    } catch (const std::exception& e) {
      keepFailure("arm", k, text);
      ADD_FAILURE() << "case " << k << ": not an InputError: " << e.what();
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "arm files: " << cases << " cases, " << accepted << " accepted, " << refused << " refused, "
            << seconds << " s\n";
  EXPECT_GT(refused, 0);
  EXPECT_GT(accepted, 0);  // the mutations are small enough to leave some files valid
}

TEST(FuzzMutation, UrdfArmLoaderAcceptsOrRaisesInputError) {
  const std::string urdf = readText(kCorpus / "urdf" / "seed-3r.urdf");
  const std::string yaml = readText(kCorpus / "urdf" / "seed-3r-urdf.yaml");
  const fs::path dir = fs::temp_directory_path() / ("ejtune-fuzz-urdf-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::mt19937_64 rng(fuzzSeed() + 1);
  const int cases = scaled(400);
  int accepted = 0, refused = 0;
  for (int k = 0; k < cases; ++k) {
    const std::string text = mutated(urdf, rng);
    std::ofstream(dir / "seed-3r.urdf", std::ios::binary | std::ios::trunc) << text;
    try {
      parseArmYaml(yaml, (dir / "arm.yaml").string());
      ++accepted;
    } catch (const InputError&) {
      ++refused;
    } catch (const std::exception& e) {
      keepFailure("urdf", k, text);
      ADD_FAILURE() << "case " << k << ": not an InputError: " << e.what();
    }
  }
  fs::remove_all(dir);
  std::cout << "URDF files: " << cases << " cases, " << accepted << " accepted, " << refused << " refused\n";
  EXPECT_GT(refused, 0);
}

TEST(FuzzMutation, ExpressionsGiveAFiniteValueOrInvalidArgument) {
  std::vector<std::string> seeds;
  std::istringstream lines(readText(kCorpus / "expressions.txt"));
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) seeds.push_back(line);
  std::mt19937_64 rng(fuzzSeed() + 2);
  const int cases = scaled(20000);
  int values = 0, refused = 0;
  for (int k = 0; k < cases; ++k) {
    const std::string text = mutated(seeds[rng() % seeds.size()], rng);
    try {
      for (double v : evaluateList(text)) EXPECT_TRUE(std::isfinite(v)) << text;
      ++values;
    } catch (const std::invalid_argument& e) {
      EXPECT_LT(std::string(e.what()).size(), 400u) << "a message that quotes a whole hostile input";
      ++refused;
    } catch (const std::exception& e) {
      keepFailure("expression", k, text);
      ADD_FAILURE() << "case " << k << ": " << e.what();
    }
  }
  std::cout << "expressions: " << cases << " cases, " << values << " values, " << refused << " refused\n";
  EXPECT_GT(values, 0);
  EXPECT_GT(refused, 0);
}

// Runs ejtune with `args`; returns the wait status, stdout in `out`.
int runEjtune(const std::vector<std::string>& args, std::string& out) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipe_fds[1], 1);
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    const int null_fd = open("/dev/null", O_WRONLY);
    dup2(null_fd, 2);
    std::vector<char*> argv;
    std::string binary = EJTUNE_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  out.clear();
  char buf[4096];
  for (ssize_t n; (n = read(pipe_fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(pipe_fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

TEST(FuzzMutation, RestLogsGiveAFitOrRaiseInputError) {
  // identify's log reader and fit (issue 24): a mutated log is read and fitted, or refused naming it.
  const auto seeds = corpus(kCorpus / "rest_logs", ".csv");
  ASSERT_GE(seeds.size(), 2u);
  const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/planar-2r.yaml");
  std::mt19937_64 rng(fuzzSeed());
  int fitted = 0, refused = 0;
  for (int k = 0, cases = scaled(2000); k < cases; ++k) {
    const std::string text = mutated(seeds[rng() % seeds.size()], rng);
    try {
      const RestLog log = parseRestLog(text, "fuzz.csv", 2);
      EXPECT_FALSE(identify(arm, log).toJson().dump().empty());
      ++fitted;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("fuzz.csv"), std::string::npos) << e.what();
      ++refused;
    } catch (const std::exception& e) {
      keepFailure("rest-log", k, text);
      ADD_FAILURE() << "case " << k << ": not an InputError: " << e.what();
    }
  }
  std::cout << "rest logs: " << fitted << " fitted, " << refused << " refused\n";
  EXPECT_GT(refused, 0);
  EXPECT_GT(fitted, 0);
}

TEST(FuzzMutation, CommandLineExitsZeroOrTwoWithOneJsonObject) {
  std::vector<std::vector<std::string>> seeds;
  std::istringstream lines(readText(kCorpus / "flags.txt"));
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) seeds.push_back(words(line));
  const std::string arm = (fs::path(EJTUNE_SOURCE_DIR) / "arms" / "seed-3r.yaml").string();
  std::mt19937_64 rng(fuzzSeed() + 3);
  const int cases = scaled(150);
  int ok = 0, bad = 0;
  for (int k = 0; k < cases; ++k) {
    std::vector<std::string> args = seeds[rng() % seeds.size()];
    for (auto& a : args)
      if (a == "ARM") a = arm;
    // Mutate the value of one or two flags (never the subcommand, the arm or --json).
    for (int m = 0; m < 1 + static_cast<int>(rng() % 2); ++m) {
      const std::size_t i = 2 + rng() % (args.size() - 3);
      if (args[i] == "--json") continue;
      if (rng() % 4 == 0) args[i] = kTokens[rng() % kTokens.size()];  // a whole value (or flag) replaced
      else mutate(args[i], rng);
      args[i].erase(std::remove(args[i].begin(), args[i].end(), '\0'), args[i].end());  // argv has no NULs
    }
    std::string out;
    const int status = runEjtune(args, out);
    std::string line;
    for (const auto& a : args) line += a + " ";
    ASSERT_TRUE(WIFEXITED(status)) << "case " << k << " ended by signal " << WTERMSIG(status) << ": " << line;
    const int code = WEXITSTATUS(status);
    EXPECT_TRUE(code == 0 || code == 2) << "case " << k << ": exit " << code << ": " << line;
    // After a bare `--` nothing is a flag, not even --json: then stdout is free text.
    if (std::find(args.begin(), args.end(), "--") != args.end()) continue;
    const auto json = nlohmann::json::parse(out, nullptr, false);
    EXPECT_FALSE(json.is_discarded()) << "case " << k << ": stdout is not one JSON object: " << line << "\n" << out;
    if (code == 2 && !json.is_discarded()) {
      EXPECT_EQ(json.value("exit", 0), 2) << line;
      EXPECT_TRUE(json.contains("error") && json["error"].contains("message")) << line;
    }
    if (code != 0 && code != 2) keepFailure("flags", k, line);
    (code == 0 ? ok : bad)++;
  }
  std::cout << "command lines: " << cases << " cases, " << ok << " exit 0, " << bad << " exit 2\n";
  EXPECT_GT(bad, 0);
}

}  // namespace
}  // namespace ejtune
