// libFuzzer target for the `pi` expression parser behind every number and vector flag and
// scenario-file entry (issue 15, item 7): any bytes give finite values or std::invalid_argument
// with a short message — never another exception, a stack overflow or undefined behaviour.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "model/expression.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const double v : ejtune::evaluateList(text)) {
      if (!std::isfinite(v)) {
        std::fprintf(stderr, "a non-finite value accepted\n");
        std::abort();
      }
    }
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).size() >= 400) {
      std::fprintf(stderr, "a message of %zu characters (it quotes the whole input)\n", std::string(e.what()).size());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not std::invalid_argument: %s\n", e.what());
    std::abort();
  }
  return 0;
}
