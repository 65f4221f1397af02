// The CMA-ES of `flocksim tune` behind an interface without pagmo. Its one
// implementation (cmaes_pagmo.cpp) is a module of its own, flocksim_cmaes.so,
// loaded by the first tune: libpagmo's static initialisers (its
// boost::serialization registrations, 70 % of the process start of every
// command when the CLI linked it) then run for `tune` only (docs/performance.md).
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace flocksim {

/// What the optimiser's problem asks: known points answered, unknown ones recorded.
struct CmaesOracle {
  std::map<std::vector<double>, double> known;  ///< unit-cube point -> fitness (minimised)
  std::vector<std::vector<double>> asked;       ///< every point asked for, in order (the caller clears it)
};

/// One CMA-ES run over the unit cube [0, 1]^dim, its fitness read from an oracle.
class CmaesSearch {
 public:
  virtual ~CmaesSearch() = default;
  /// Evolves a copy of the state by one generation, answering unknown points
  /// with 0, and returns the points asked for in order; the state is unchanged.
  virtual std::vector<std::vector<double>> probe() = 0;
  /// Evolves the state by one generation, every point answered from the oracle.
  virtual void advance() = 0;
};

/// The module's one entry point (C linkage, found by dlsym): a search whose
/// population is `initial` (each answered from `oracle`, which must outlive
/// the search), seeded with `population_seed` and `algorithm_seed`.
using CmaesCreate = CmaesSearch* (*)(CmaesOracle* oracle, std::size_t dim,
                                     const std::vector<std::vector<double>>* initial, unsigned population_seed,
                                     unsigned algorithm_seed);
inline constexpr const char* kCmaesCreateSymbol = "flocksim_cmaes_create";
inline constexpr const char* kCmaesModuleName = "flocksim_cmaes.so";

/// Loads flocksim_cmaes.so (next to the executable in a build tree, or in the
/// installed lib/flocksim/) once; throws std::runtime_error naming the paths
/// tried when it cannot be loaded. A tune calls it before anything runs.
void load_cmaes_module();

/// Creates a search (load_cmaes_module() first, if not yet done).
std::unique_ptr<CmaesSearch> make_cmaes_search(CmaesOracle& oracle, std::size_t dim,
                                               const std::vector<std::vector<double>>& initial,
                                               unsigned population_seed, unsigned algorithm_seed);

}  // namespace flocksim
