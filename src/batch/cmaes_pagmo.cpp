// pagmo2's CMA-ES for `flocksim tune` (src/batch/cmaes.hpp): the whole of
// flocksim_cmaes.so, the only code that links libpagmo.
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <utility>

#include "batch/cmaes.hpp"

namespace flocksim {
namespace {

struct OracleProblem {
  CmaesOracle* oracle = nullptr;
  std::size_t dim = 1;
  pagmo::vector_double fitness(const pagmo::vector_double& u) const {
    oracle->asked.push_back(u);
    const auto it = oracle->known.find(u);
    return {it == oracle->known.end() ? 0.0 : it->second};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dim, 0.0), pagmo::vector_double(dim, 1.0)};
  }
};

class PagmoCmaes final : public CmaesSearch {
 public:
  PagmoCmaes(CmaesOracle* oracle, std::size_t dim, const std::vector<std::vector<double>>& initial,
             unsigned population_seed, unsigned algorithm_seed)
      : oracle_(oracle),
        pop_{pagmo::problem{OracleProblem{oracle, dim}}, 0u, population_seed},
        // One generation per evolve() call, its state kept between calls (memory);
        // no tolerance stop (xtol, ftol < 0): the caller's budget ends the search.
        algo_{pagmo::cmaes(1u, -1, -1, -1, -1, 0.3, -1.0, -1.0, true, true, algorithm_seed)} {
    for (const auto& u : initial) pop_.push_back(u);
  }

  std::vector<std::vector<double>> probe() override {
    pagmo::algorithm probe = algo_;
    pagmo::population scratch = pop_;
    const std::size_t before = oracle_->asked.size();
    scratch = probe.evolve(scratch);
    return {oracle_->asked.begin() + static_cast<std::ptrdiff_t>(before), oracle_->asked.end()};
  }

  void advance() override { pop_ = algo_.evolve(pop_); }

 private:
  CmaesOracle* oracle_;
  pagmo::population pop_;
  pagmo::algorithm algo_;
};

}  // namespace
}  // namespace flocksim

extern "C" flocksim::CmaesSearch* flocksim_cmaes_create(flocksim::CmaesOracle* oracle, std::size_t dim,
                                                         const std::vector<std::vector<double>>* initial,
                                                         unsigned population_seed, unsigned algorithm_seed) {
  return new flocksim::PagmoCmaes(oracle, dim, *initial, population_seed, algorithm_seed);
}
