// The neighbour graph G(t) of docs/metrics.md §M and its connected components.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "flocksim/spatial_grid.hpp"
#include "flocksim/swarm_metrics.hpp"
#include "world/parallel_for.hpp"

namespace flocksim {

namespace {

// Keeps the k nearest of `found` to p (ties by index, so the result never
// depends on the grid's bucket order), in ascending index order.
void keep_nearest(const std::vector<Vec3>& positions, const Vec3& p, int k, const PeriodicBox& box,
                  std::vector<int>& found) {
  if (static_cast<int>(found.size()) <= k) return;
  std::vector<std::pair<double, int>> by_distance;
  by_distance.reserve(found.size());
  for (int j : found) by_distance.emplace_back(box.offset(p, positions[j]).squaredNorm(), j);
  std::nth_element(by_distance.begin(), by_distance.begin() + k, by_distance.end());
  found.clear();
  for (int m = 0; m < k; ++m) found.push_back(by_distance[m].second);
  std::sort(found.begin(), found.end());
}

// G's rows, r-disk, open world, by a cell list of their own instead of
// SpatialGrid queries (the metrics' largest per-step cost at 10⁴ robots): cells of
// edge r·(1 + 1e-9) over the occupied box, each agent tested against the 3×3×3
// cells around its own by squared distance, with SpatialGrid::within's exact test
// (‖q − p‖ < r) only where rounding could decide, so the links are the same; each
// row sorted ascending, as the grid gives it (the sums over a row keep their order).
// False: a periodic box, a non-finite position, or a cloud whose box would hold
// many more cells than agents; the caller then queries the grid.
bool rows_by_cells(const std::vector<Vec3>& positions, double r, int threads, LinkGraph& g) {
  const int n = static_cast<int>(positions.size());
  Vec3 lo = positions[0], hi = positions[0];
  for (const Vec3& p : positions) {
    if (!p.allFinite()) return false;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double cell = r * (1.0 + 1e-9);
  long long dims[3];
  double cells = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double span = std::floor((hi[k] - lo[k]) / cell) + 1.0;
    if (!(span < 1e9)) return false;
    dims[k] = static_cast<long long>(span);
    cells *= span;
  }
  if (cells > 2.0 * n + 64.0) return false;
  const auto coord = [&](const Vec3& p, int k) {
    return std::clamp(static_cast<long long>((p[k] - lo[k]) / cell), 0LL, dims[k] - 1);
  };
  const auto index_of = [&](long long x, long long y, long long z) { return (x * dims[1] + y) * dims[2] + z; };
  // Counting sort of the agents by cell, ascending index within a cell.
  std::vector<int> start(static_cast<std::size_t>(cells) + 1, 0), entries(static_cast<std::size_t>(n));
  std::vector<long long> cell_of(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vec3& p = positions[static_cast<std::size_t>(i)];
    cell_of[static_cast<std::size_t>(i)] = index_of(coord(p, 0), coord(p, 1), coord(p, 2));
    ++start[static_cast<std::size_t>(cell_of[static_cast<std::size_t>(i)]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int i = 0; i < n; ++i) entries[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[static_cast<std::size_t>(i)])]++)] = i;
  }
  const double r2 = r * r, below = r2 * (1.0 - 1e-12), above = r2 * (1.0 + 1e-12);
  const int blocks = threads > 1 ? 4 * threads : 1;
  std::vector<std::vector<int>> adjacency(static_cast<std::size_t>(blocks));
  parallel_for(blocks, threads, [&](int b) {
    const int begin = static_cast<int>(static_cast<long long>(n) * b / blocks);
    const int end = static_cast<int>(static_cast<long long>(n) * (b + 1) / blocks);
    // One block writes G's own array; each row's links are appended in place (no copy).
    std::vector<int>& out = blocks == 1 ? g.adjacency : adjacency[static_cast<std::size_t>(b)];
    out.reserve(static_cast<std::size_t>(end - begin) * 32);
    for (int i = begin; i < end; ++i) {
      const Vec3& p = positions[static_cast<std::size_t>(i)];
      const long long cx = coord(p, 0), cy = coord(p, 1), cz = coord(p, 2);
      const std::size_t row = out.size();
      for (long long x = std::max(0LL, cx - 1); x <= std::min(dims[0] - 1, cx + 1); ++x)
        for (long long y = std::max(0LL, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y)
          for (long long z = std::max(0LL, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z) {
            const std::size_t c = static_cast<std::size_t>(index_of(x, y, z));
            for (int e = start[c]; e < start[c + 1]; ++e) {
              const int j = entries[static_cast<std::size_t>(e)];
              if (j == i) continue;
              const Vec3 d = positions[static_cast<std::size_t>(j)] - p;
              const double d2 = d.squaredNorm();
              if (d2 < below || (d2 < above && d.norm() < r)) out.push_back(j);
            }
          }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(row), out.end());
      g.offsets[i + 1] = static_cast<int>(out.size());  // within the block; shifted below
    }
  });
  if (blocks == 1) return true;
  std::size_t total = 0;
  for (const auto& a : adjacency) total += a.size();
  g.adjacency.reserve(total);
  for (int b = 0; b < blocks; ++b) {
    const int begin = static_cast<int>(static_cast<long long>(n) * b / blocks);
    const int end = static_cast<int>(static_cast<long long>(n) * (b + 1) / blocks);
    const int shift = static_cast<int>(g.adjacency.size());
    for (int i = begin; i < end; ++i) g.offsets[i + 1] += shift;
    g.adjacency.insert(g.adjacency.end(), adjacency[static_cast<std::size_t>(b)].begin(),
                       adjacency[static_cast<std::size_t>(b)].end());
  }
  return true;
}

}  // namespace

LinkGraph build_link_graph(const std::vector<Vec3>& positions, const LinkOptions& options) {
  return build_link_graph(positions, options, 1);
}

LinkGraph build_link_graph(const std::vector<Vec3>& positions, const LinkOptions& options, int threads) {
  if (!std::isfinite(options.range)) throw std::invalid_argument("build_link_graph: range must be finite");
  if (options.k_nearest < 0) throw std::invalid_argument("build_link_graph: k_nearest must be >= 0");
  const int n = static_cast<int>(positions.size());
  LinkGraph g;
  g.offsets.assign(n + 1, 0);
  if (n == 0 || !(options.range > 0.0)) return g;

  if (options.k_nearest == 0 && !is_periodic(options.box) && rows_by_cells(positions, options.range, threads, g)) return g;

  SpatialGrid grid;
  grid.build(positions, options.range, is_periodic(options.box) ? &options.box : nullptr);
  std::vector<int> found;

  if (options.k_nearest == 0) {
    // The r-disk relation is symmetric as computed (‖a − b‖ and ‖b − a‖ round
    // identically), so the rows can be written directly: each of a few blocks of
    // consecutive rows into its own buffer, on the threads, then joined in order.
    const int blocks = threads > 1 ? 4 * threads : 1;
    std::vector<std::vector<int>> adjacency(static_cast<std::size_t>(blocks));
    parallel_for(blocks, threads, [&](int b) {
      const int begin = static_cast<int>(static_cast<long long>(n) * b / blocks);
      const int end = static_cast<int>(static_cast<long long>(n) * (b + 1) / blocks);
      std::vector<int>& out = blocks == 1 ? g.adjacency : adjacency[static_cast<std::size_t>(b)];
      std::vector<int> near;
      for (int i = begin; i < end; ++i) {
        near.clear();
        grid.query(positions[i], options.range, near);
        for (int j : near)
          if (j != i) out.push_back(j);
        g.offsets[i + 1] = static_cast<int>(out.size());  // within the block; shifted below
      }
    });
    if (blocks > 1) {
      std::size_t total = 0;
      for (const auto& a : adjacency) total += a.size();
      g.adjacency.reserve(total);
      for (int b = 0; b < blocks; ++b) {
        const int begin = static_cast<int>(static_cast<long long>(n) * b / blocks);
        const int end = static_cast<int>(static_cast<long long>(n) * (b + 1) / blocks);
        const int shift = static_cast<int>(g.adjacency.size());
        for (int i = begin; i < end; ++i) g.offsets[i + 1] += shift;
        g.adjacency.insert(g.adjacency.end(), adjacency[static_cast<std::size_t>(b)].begin(),
                           adjacency[static_cast<std::size_t>(b)].end());
      }
    }
    return g;
  }

  // k nearest is not symmetric: collect both directions of every kept link,
  // then sort and deduplicate into rows.
  std::vector<std::pair<int, int>> links;
  for (int i = 0; i < n; ++i) {
    found.clear();
    grid.query(positions[i], options.range, found);
    found.erase(std::remove(found.begin(), found.end(), i), found.end());
    keep_nearest(positions, positions[i], options.k_nearest, options.box, found);
    for (int j : found) {
      links.emplace_back(i, j);
      links.emplace_back(j, i);
    }
  }
  std::sort(links.begin(), links.end());
  links.erase(std::unique(links.begin(), links.end()), links.end());
  g.adjacency.reserve(links.size());
  for (const auto& [i, j] : links) {
    g.adjacency.push_back(j);
    ++g.offsets[i + 1];
  }
  for (int i = 0; i < n; ++i) g.offsets[i + 1] += g.offsets[i];
  return g;
}

bool link_graph_from_candidates(const std::vector<Vec3>& positions, const LinkOptions& options,
                                const LinkCandidates& candidates, LinkGraph& graph) {
  return link_graph_from_candidates(positions, options, candidates, graph, 1);
}

bool link_graph_from_candidates(const std::vector<Vec3>& positions, const LinkOptions& options,
                                const LinkCandidates& candidates, LinkGraph& graph, int threads) {
  const int n = static_cast<int>(positions.size());
  if (candidates.lists == nullptr || static_cast<int>(candidates.lists->size()) != n || options.k_nearest != 0 ||
      !std::isfinite(options.range) || !(options.range <= candidates.reach))
    return false;
  // Written into `graph` in place: a run calls this every step at the same N,
  // and a fresh G of 10⁴ robots was megabytes of new pages each time.
  graph.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  if (n == 0 || !(options.range > 0.0)) {
    graph.adjacency.clear();
    return true;
  }
  const double r = options.range;
  const PeriodicBox& box = options.box;
  const bool periodic = is_periodic(box);
  const auto& lists = *candidates.lists;
  // At r = reach every candidate passed this very test already (the ARGoS workload:
  // sensing, radio and link ranges alike), so only i itself is dropped.
  const bool all_in = r == candidates.reach;
  // SpatialGrid::within's test: filtering query(p, reach) by it is query(p, r) exactly.
  const auto linked = [&](int i, int j) {
    if (j == i) return false;
    if (all_in) return true;
    const Vec3& p = positions[static_cast<std::size_t>(i)];
    const Vec3& q = positions[static_cast<std::size_t>(j)];
    return (periodic ? box.offset(p, q).norm() : (q - p).norm()) < r;
  };
  // Two passes over the rows, each spread over the threads: the row lengths,
  // then (after their prefix sums) each row written at its place. The graph
  // cannot depend on the thread count.
  parallel_for(n, threads, [&](int i) {
    const std::vector<int>& near = lists[static_cast<std::size_t>(i)];
    int k = 0;
    if (all_in)  // the list less i itself, found by bisection (the lists ascend)
      k = static_cast<int>(near.size()) - (std::binary_search(near.begin(), near.end(), i) ? 1 : 0);
    else
      for (int j : near) k += linked(i, j) ? 1 : 0;
    graph.offsets[static_cast<std::size_t>(i) + 1] = k;
  });
  for (int i = 0; i < n; ++i) graph.offsets[static_cast<std::size_t>(i) + 1] += graph.offsets[static_cast<std::size_t>(i)];
  // Every entry is written below: a kept G of the same size is not zeroed first.
  graph.adjacency.resize(static_cast<std::size_t>(graph.offsets[static_cast<std::size_t>(n)]));
  parallel_for(n, threads, [&](int i) {
    const std::vector<int>& near = lists[static_cast<std::size_t>(i)];
    int* out = graph.adjacency.data() + graph.offsets[static_cast<std::size_t>(i)];
    if (all_in) {  // the list around i itself: two block copies
      const auto self = std::lower_bound(near.begin(), near.end(), i);
      out = std::copy(near.begin(), self, out);
      std::copy(self != near.end() && *self == i ? self + 1 : self, near.end(), out);
      return;
    }
    for (int j : near)
      if (linked(i, j)) *out++ = j;
  });
  return true;
}

void connected_components(const LinkGraph& graph, Components& c, std::vector<int>& queue_storage) {
  const int n = graph.size();
  // Only the counts reset: `c.label` keeps its storage when the caller keeps `c`.
  c.count = 0;
  c.largest = 0;
  c.label.assign(static_cast<std::size_t>(n), -1);
  queue_storage.resize(static_cast<std::size_t>(n));
  // Raw pointers, the queue sized once: through the vectors every label
  // written made the compiler reload their storage before the next test (the
  // ARGoS 10⁴ workload's 550 k row entries a step).
  int* __restrict__ label = c.label.data();
  int* __restrict__ queue = queue_storage.data();
  const int* adjacency = graph.adjacency.data();
  const int* offsets = graph.offsets.data();
  for (int root = 0; root < n; ++root) {
    if (label[root] >= 0) continue;
    const int id = c.count;
    int tail = 0;
    queue[tail++] = root;
    label[root] = id;
    for (int head = 0; head < tail; ++head) {
      const int i = queue[head];
      for (const int *j = adjacency + offsets[i], *e = adjacency + offsets[i + 1]; j != e; ++j)
        if (label[*j] < 0) {
          label[*j] = id;
          queue[tail++] = *j;
        }
    }
    c.largest = std::max(c.largest, tail);
    ++c.count;
  }
}

Components connected_components(const LinkGraph& graph) {
  Components c;
  std::vector<int> queue;
  connected_components(graph, c, queue);
  return c;
}

double union_fraction(const Components& components) {
  const int n = static_cast<int>(components.label.size());
  if (n <= 1) return 1.0;
  return static_cast<double>(n - components.count) / static_cast<double>(n - 1);
}

double union_fraction(const LinkGraph& graph) { return union_fraction(connected_components(graph)); }

double largest_cluster_fraction(const Components& components) {
  const int n = static_cast<int>(components.label.size());
  if (n == 0) return 1.0;
  return static_cast<double>(components.largest) / static_cast<double>(n);
}

}  // namespace flocksim
