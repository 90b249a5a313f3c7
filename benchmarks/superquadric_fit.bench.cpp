// Superquadric fitting: time against point count per model family, the Ceres-solver backend on
// the same clouds, the EMS recovery protocol per condition (success rate, median time), and what
// bounds the harder conditions (the estimator started from the true shape).
//   bench_superquadric_fit --benchmark_filter=Fit
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "fixtures.hpp"

namespace sq = tooluse::superquadric;

namespace {

sq::ModelChoice choice_for(sq::ModelKind kind) {
  switch (kind) {
    case sq::ModelKind::superparaboloid: return sq::ModelChoice::superparaboloid;
    case sq::ModelKind::tapered_superellipsoid: return sq::ModelChoice::tapered_superellipsoid;
    case sq::ModelKind::bent_superellipsoid: return sq::ModelChoice::bent_superellipsoid;
    case sq::ModelKind::superellipsoid: break;
  }
  return sq::ModelChoice::superellipsoid;
}

void fit_benchmark(benchmark::State& state, sq::ModelKind kind, sq::FitBackend backend) {
  const sq::SuperquadricModel truth = tooluse::bench::part(kind);
  const tooluse::Points3 cloud = tooluse::bench::cloud_of(truth, state.range(0));
  sq::FitOptions options;
  options.model = choice_for(kind);
  options.backend = backend;
  sq::FitResult r;
  for (auto _ : state) {
    r = sq::fit(cloud, options);
    benchmark::DoNotOptimize(r.model.scale.data());
  }
  state.counters["points"] = static_cast<double>(cloud.cols());
  state.counters["error"] = sq::recovery_error(truth, r.model);  // outside the timed loop
}

void BM_Fit_Superellipsoid(benchmark::State& s) { fit_benchmark(s, sq::ModelKind::superellipsoid, sq::FitBackend::native); }
void BM_Fit_Superellipsoid_CeresSolver(benchmark::State& s) {
  fit_benchmark(s, sq::ModelKind::superellipsoid, sq::FitBackend::ceres);
}
void BM_Fit_Superparaboloid(benchmark::State& s) { fit_benchmark(s, sq::ModelKind::superparaboloid, sq::FitBackend::native); }
void BM_Fit_Tapered(benchmark::State& s) { fit_benchmark(s, sq::ModelKind::tapered_superellipsoid, sq::FitBackend::native); }
void BM_Fit_Bent(benchmark::State& s) { fit_benchmark(s, sq::ModelKind::bent_superellipsoid, sq::FitBackend::native); }

#define TOOLUSE_POINT_COUNTS ->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond)
BENCHMARK(BM_Fit_Superellipsoid) TOOLUSE_POINT_COUNTS;
BENCHMARK(BM_Fit_Superellipsoid_CeresSolver) TOOLUSE_POINT_COUNTS;
BENCHMARK(BM_Fit_Superparaboloid) TOOLUSE_POINT_COUNTS;
BENCHMARK(BM_Fit_Tapered) TOOLUSE_POINT_COUNTS;
BENCHMARK(BM_Fit_Bent) TOOLUSE_POINT_COUNTS;

// The analytic superellipsoid residual with its gradients, alone: what one evaluation of the fit's
// inner loop costs per point (`ns_per_point`).
void BM_Residual_Superellipsoid(benchmark::State& state) {
  const sq::SuperquadricModel truth = tooluse::bench::part(sq::ModelKind::superellipsoid);
  const tooluse::Points3 shape_points = truth.world_T_shape.inverse() * tooluse::bench::cloud_of(truth, state.range(0));
  const double shape[5] = {truth.scale(0), truth.scale(1), truth.scale(2), truth.e1, truth.e2};
  sq::SuperellipsoidAnalyticResidual residual;
  Eigen::VectorXd r;
  sq::BatchJacobians<5> jacobians;
  for (auto _ : state) {
    residual.evaluate(shape, shape_points, r, &jacobians);
    benchmark::DoNotOptimize(r.data());
    benchmark::DoNotOptimize(jacobians.J_r_shape.data());
  }
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(shape_points.cols()),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Residual_Superellipsoid)->Arg(200)->Arg(1000);

// The EMS protocol: each iteration fits `cases` fixed-seed shapes of one condition, the cloud
// sampled one way (arc length, voxel grid, parametric grid), and scores every fit both ways:
// success_pct with arc-length surfaces, success_grid_pct with 60 x 120 parametric grids.
// /<condition>/<cases>/<sampling>/<robust initial spread: 0 the default, mean-based; 1 median-based>
void BM_Recovery(benchmark::State& state) {
  const auto condition = static_cast<sq::RecoveryCondition>(state.range(0));
  const int cases = static_cast<int>(state.range(1));
  const auto sampling = static_cast<sq::RecoverySampling>(state.range(2));
  sq::FitOptions options;
  options.explore_estimator.robust_initial_spread = options.refine_estimator.robust_initial_spread = state.range(3) != 0;
  std::vector<sq::RecoveryCase> inputs;
  for (int k = 0; k < cases; ++k) inputs.push_back(sq::make_recovery_case(condition, 1000 + static_cast<std::uint64_t>(k), sampling));
  int successes = 0, grid_successes = 0;
  std::vector<double> times;
  double points = 0;
  for (auto _ : state) {
    successes = grid_successes = 0;
    times.clear();
    for (const auto& c : inputs) {
      const sq::FitResult r = sq::fit(c.cloud, options);
      times.push_back(r.time_ms);
      successes += sq::recovery_error(c.truth, r.model) < 0.05;
      grid_successes += sq::recovery_error(c.truth, r.model, sq::RecoveryScoring::parametric_grid) < 0.05;
      points += static_cast<double>(c.cloud.cols());
    }
  }
  std::sort(times.begin(), times.end());
  state.SetLabel(std::string(sq::to_string(condition)) + ", " + std::string(sq::to_string(sampling)));
  state.counters["success_pct"] = 100.0 * successes / cases;
  state.counters["success_grid_pct"] = 100.0 * grid_successes / cases;
  state.counters["median_fit_ms"] = times[times.size() / 2];
  state.counters["mean_points"] = points / (static_cast<double>(cases) * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_Recovery)->ArgsProduct({{0, 1, 2, 3, 4, 5}, {120}, {0, 1, 2}, {0, 1}})->Iterations(1)->Unit(benchmark::kMillisecond);

// The outlier model's settings on EMS's outliers and on clutter near the object, on seeds the tests
// do not use (2000-2199): /<density: 0 uniform box, 1 box and Gaussian>/<prior share, %>/
// <estimated: 0 or 1>/<sampling>/<condition: 3 EMS's outliers, 5 clutter>.
void BM_RecoveryOutlierModel(benchmark::State& state) {
  sq::FitOptions options;
  options.outlier_model = state.range(0) == 0 ? sq::OutlierModel::uniform_box : sq::OutlierModel::box_and_gaussian;
  for (sq::EstimatorOptions* e : {&options.explore_estimator, &options.refine_estimator}) {
    e->outlier_ratio = static_cast<double>(state.range(1)) / 100.0;
    e->estimate_outlier_ratio = state.range(2) != 0;
  }
  const auto sampling = static_cast<sq::RecoverySampling>(state.range(3));
  const auto condition = static_cast<sq::RecoveryCondition>(state.range(4));
  constexpr int kCases = 200;
  int successes = 0;
  for (auto _ : state) {
    successes = 0;
    for (int k = 0; k < kCases; ++k) {
      const sq::RecoveryCase c =
          sq::make_recovery_case(condition, 2000 + static_cast<std::uint64_t>(k), sampling);
      successes += sq::recovery_error(c.truth, sq::fit(c.cloud, options).model) < 0.05;
    }
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "uniform box" : "box and Gaussian") + ", " + std::string(sq::to_string(sampling)) +
                 ", " + std::string(sq::to_string(condition)));
  state.counters["success_pct"] = 100.0 * successes / kCases;
}
BENCHMARK(BM_RecoveryOutlierModel)
    ->ArgsProduct({{0}, {10, 20, 30, 40}, {0}, {0, 1}, {3}})
    ->ArgsProduct({{0}, {10}, {1}, {0, 1}, {3}})
    ->ArgsProduct({{1}, {10}, {1}, {0, 1}, {3}})
    ->ArgsProduct({{1}, {20, 30}, {0}, {0, 1}, {3}})
    ->ArgsProduct({{0}, {20}, {0}, {0, 1}, {5}})
    ->ArgsProduct({{1}, {10}, {1}, {0, 1}, {5}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// How many points the final refinement needs, on seeds the tests do not use (2000-2199):
// /<max_final_points>/<sampling>/<condition>.
void BM_RecoveryFinalPoints(benchmark::State& state) {
  sq::FitOptions options;
  options.max_final_points = static_cast<int>(state.range(0));
  const auto sampling = static_cast<sq::RecoverySampling>(state.range(1));
  const auto condition = static_cast<sq::RecoveryCondition>(state.range(2));
  constexpr int kCases = 200;
  std::vector<sq::RecoveryCase> inputs;
  for (int k = 0; k < kCases; ++k) inputs.push_back(sq::make_recovery_case(condition, 2000 + static_cast<std::uint64_t>(k), sampling));
  int successes = 0;
  std::vector<double> times;
  for (auto _ : state) {
    successes = 0;
    times.clear();
    for (const auto& c : inputs) {
      const sq::FitResult r = sq::fit(c.cloud, options);
      times.push_back(r.time_ms);
      successes += sq::recovery_error(c.truth, r.model) < 0.05;
    }
  }
  std::sort(times.begin(), times.end());
  state.SetLabel(std::string(sq::to_string(sampling)) + ", " + std::string(sq::to_string(condition)));
  state.counters["success_pct"] = 100.0 * successes / kCases;
  state.counters["median_fit_ms"] = times[times.size() / 2];
}
BENCHMARK(BM_RecoveryFinalPoints)
    ->ArgsProduct({{300, 500, 700, 1500}, {0, 1}, {0, 1, 2, 3, 4, 5}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// What bounds a condition's success: the estimator run from the true shape (on the fit's own
// refinement subsample and outlier model). `truth_start_pct` counts the cases where even that run
// ends within the protocol's tolerance; `search_failures` those the fit missed although the true
// shape's optimum is within tolerance and more likely than the fit's.
void BM_RecoveryFromTruth(benchmark::State& state) {
  namespace d = sq::detail;
  const auto condition = static_cast<sq::RecoveryCondition>(state.range(0));
  const int cases = static_cast<int>(state.range(1));
  int within = 0, search_failures = 0;
  for (auto _ : state) {
    within = search_failures = 0;
    for (int k = 0; k < cases; ++k) {
      const sq::RecoveryCase c = sq::make_recovery_case(condition, 1000 + static_cast<std::uint64_t>(k));
      const sq::FitOptions options;
      const sq::FitResult fitted = sq::fit(c.cloud, options);
      const d::RobustFrame frame = d::robust_frame(c.cloud);
      const tooluse::Points3 refine = d::subsample(c.cloud, options.max_final_points, options.seed + 1);
      d::ModelFitter<sq::SuperellipsoidModel> fitter(frame, options);
      auto start_at = [](const sq::SuperquadricModel& m) {
        sq::ShapeState<5> s;
        s.shape << m.scale, m.e1, m.e2;
        s.world_R_shape = m.world_T_shape.linear();
        s.world_t_shape = m.world_T_shape.translation();
        return s;
      };
      int iterations = 0, runs = 0;
      const d::Candidate from_truth = fitter.run(refine, start_at(c.truth), iterations, runs, true);
      const d::Candidate from_fit = fitter.run(refine, start_at(fitted.model), iterations, runs, true);
      const bool truth_ok = sq::recovery_error(c.truth, d::to_model(from_truth)) < 0.05;
      within += truth_ok;
      search_failures += truth_ok && sq::recovery_error(c.truth, fitted.model) >= 0.05 &&
                         from_truth.report.negative_log_likelihood <
                             from_fit.report.negative_log_likelihood - 1e-3 * static_cast<double>(refine.cols());
    }
  }
  state.SetLabel(std::string(sq::to_string(condition)));
  state.counters["truth_start_pct"] = 100.0 * within / cases;
  state.counters["search_failures"] = search_failures;
}
BENCHMARK(BM_RecoveryFromTruth)->ArgsProduct({{2, 3}, {100}})->Iterations(1)->Unit(benchmark::kMillisecond);
