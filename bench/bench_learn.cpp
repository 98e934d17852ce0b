// The goal network's and the potential head's inference cost per config (one forward call,
// batch 1, on one thread as the evaluation workers run it), as a ratio to the small config in the
// same run, and the BLAS library the process actually loaded (Debian's libblas.so.3 alternative:
// the reference BLAS is much slower than OpenBLAS).
//
// Usage: bench_learn [REPEATS]   (default 20 calls per config after 2 warm-up calls)
#include <beyond/core/table.hpp>
#include <beyond/learn/goal_net.hpp>
#include <beyond/learn/potential_net.hpp>

#include <link.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>

using namespace beyond;

namespace {

int collect_blas(dl_phdr_info* info, size_t, void* data) {
  const std::string name = info->dlpi_name != nullptr ? info->dlpi_name : "";
  if (name.find("blas") != std::string::npos || name.find("lapack") != std::string::npos) {
    std::error_code ec;
    const fs::path real = fs::canonical(name, ec);
    static_cast<std::set<std::string>*>(data)->insert(name + " -> " +
                                                      (ec ? std::string("?") : real.string()));
  }
  return 0;
}

/// A map as sparse as a mid-episode one: ~3 % of the cells of 4 channels written.
MapInput example_input(const GoalNetConfig& c) {
  MapInput in;
  in.channels = c.channels;
  in.size = c.input_size;
  in.values.assign(static_cast<size_t>(c.channels) * c.input_size * c.input_size, 0.f);
  const size_t plane = static_cast<size_t>(c.input_size) * c.input_size;
  for (int ch : {0, 5, 30, 31})
    for (size_t i = 0; i < plane; i += 31) in.values[static_cast<size_t>(ch) * plane + i] = 1.f;
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  TextTable t;
  t.header = {"config", "input", "parameters", "ms / forward", "x small"};
  t.align = "lrrrr";
  double small_ms = 0.0;
  std::vector<std::vector<std::string>> rows;
  for (const std::string name : {"small", "small-regression", "tiny", "tiny-heatmap", "thesis"}) {
    const GoalNetConfig c = GoalNetConfig::preset(name);
    const GoalNet net(c, 1);
    const MapInput in = example_input(c);
    for (int i = 0; i < 2; ++i) net.predict(in, 0, 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    double sink = 0.0;
    for (int i = 0; i < repeats; ++i) sink += net.predict(in, i % 8, 0.1 * i).x();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        repeats;
    if (name == "small") small_ms = ms;
    t.add_row({name, std::to_string(c.channels) + "x" + std::to_string(c.input_size) + "^2",
               std::to_string(net.parameter_count()), fmt(ms, 2), fmt(ms / small_ms, 2)});
    if (sink < -1.0) std::cout << "";  // keeps the calls
  }
  // The potential head (potential_net.hpp): one forward gives every class's potentials.
  for (const std::string name : {"potential", "tiny-potential"}) {
    const PotentialNetConfig c = PotentialNetConfig::preset(name);
    const PotentialNet net(c, 1);
    MapInput in;
    in.channels = c.channels();
    in.size = c.input_size;
    in.values.assign(static_cast<size_t>(in.channels) * in.size * in.size, 0.f);
    const size_t plane = static_cast<size_t>(in.size) * in.size;
    for (int ch : {0, 5, 30, 31, 32})
      for (size_t i = 0; i < plane; i += 31) in.values[static_cast<size_t>(ch) * plane + i] = 1.f;
    std::vector<float> out;
    for (int i = 0; i < 2; ++i) net.predict(in, out);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < repeats; ++i) net.predict(in, out);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        repeats;
    t.add_row({name, std::to_string(c.channels()) + "x" + std::to_string(c.input_size) + "^2",
               std::to_string(net.parameter_count()), fmt(ms, 2), fmt(ms / small_ms, 2)});
  }
  std::set<std::string> blas;
  dl_iterate_phdr(collect_blas, &blas);
  std::cout << "goal-net and potential-net forward, batch 1, one torch thread (" << repeats
            << " calls each)\n"
            << t.markdown() << "BLAS loaded:";
  for (const auto& b : blas) std::cout << "\n  " << b;
  std::cout << (blas.empty() ? " (none found)" : "") << "\n";
  return 0;
}
