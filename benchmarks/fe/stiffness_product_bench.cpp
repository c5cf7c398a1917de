/// Which global stiffness product is faster on geogrid meshes: the assembled sparse matrix or
/// the element-by-element product (with per-element or shared element matrices)? And what does
/// the corotational internal force (fedem/fe/corotation.hpp) cost over the shared EBE product?
///   build/bin/fedem-bench-fe-product [--benchmark_filter=...]
/// Meshes: the paper's pullout grid (SS-1 preset of fedem/fe/geogrid.hpp) refined along the ribs
/// and across them, from about 1,300 to 20,000 elements.
#include <benchmark/benchmark.h>

#include "fedem/core/parallel.hpp"
#include "fedem/fe/geogrid.hpp"
#include "fedem/fe/stiffness_operator.hpp"

using namespace fedem::fe;

namespace {

/// Pullout grid with `along` elements per rib segment and `across` elements across a rib.
Mesh pullout_grid(int along, int across) {
  GeogridParams p = pullout_ss1_geogrid();
  p.elements_along = along;
  p.elements_across = across;
  return make_geogrid(p);
}

/// state.range(0): elements along, range(1): across, range(2): 0 sparse, 1 EBE own, 2 EBE shared,
/// 3 corotational internal force (EBE shared).
void BM_StiffnessProduct(benchmark::State& state) {
  const Mesh mesh = pullout_grid(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const ElasticMaterial material(2.8e9, 0.3);
  const auto kind = state.range(2) == 0 ? StiffnessProduct::kAssembledSparse : StiffnessProduct::kElementByElement;
  const auto kinematics = state.range(2) == 3 ? Kinematics::kCorotational : Kinematics::kSmallStrain;
  StiffnessOperator op(mesh, material, Hex8Formulation::kStandard, kind, state.range(2) >= 2, kinematics);
  Eigen::VectorXd u = Eigen::VectorXd::Random(op.dof_count()) * 1e-4;
  Eigen::VectorXd f(op.dof_count());
  for (auto _ : state) {
    op.internal_force(u, f);
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
  state.counters["elements"] = static_cast<double>(mesh.element_count());
  state.counters["nnz"] = static_cast<double>(op.matrix().nonZeros());
  state.counters["matrices"] = static_cast<double>(op.distinct_element_matrices());
  state.counters["threads"] = fedem::thread_count();
  state.counters["element_products_per_s"] =
      benchmark::Counter(static_cast<double>(mesh.element_count()), benchmark::Counter::kIsIterationInvariantRate);
}

void grid_sizes(benchmark::internal::Benchmark* b) {
  for (int kind = 0; kind < 4; ++kind)
    for (auto [along, across] : {std::pair{4, 1}, {4, 2}, {8, 3}, {12, 5}}) b->Args({along, across, kind});
}

}  // namespace

BENCHMARK(BM_StiffnessProduct)->Apply(grid_sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
