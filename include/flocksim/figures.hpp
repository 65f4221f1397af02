// Registered figures: what a run reports, described once. summary.json, the
// Monte-Carlo and sweep tables and the one-line outputs are written from this
// list; a method adds its own figures from its folder (MethodInfo::figures).
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flocksim {

/// In a probe's time-series row (RunProbe::series_values): the metric was not
/// computed at this step. Only in memory: the writers leave the cell empty
/// (metrics.csv) or the row out (trajectory.h5), never write a NaN.
inline constexpr double kSeriesAbsent = std::numeric_limits<double>::quiet_NaN();

/// One figure of one run: a number, or a series (one value per robot, say).
struct FigureValue {
  double value = 0.0;          ///< the figure, when not a series
  std::vector<double> series;  ///< the values, when a series
  bool is_series = false;

  static FigureValue number(double v) { return FigureValue{v, {}, false}; }
  static FigureValue list(std::vector<double> v) { return FigureValue{0.0, std::move(v), true}; }
};

/// The description of a figure: its summary.json key, unit, doc and how batches show it.
struct FigureInfo {
  std::string name;   ///< summary.json key, with its unit suffix where it has one ("spacing_error_final_m")
  std::string unit;   ///< "m", "s", "deg", "m/s", "fraction", "" (a count or a pure number)
  std::string doc;    ///< one line
  bool series = false;  ///< a list per run (FigureValue::series); never aggregated
  /// The summary.json key this figure follows (a method's figure placed among the engine's);
  /// empty: after the engine's figures, in registration order.
  std::string after;
  /// Column of its mean over a batch's runs in mc_summary.json's method_figures and in sweep.csv; empty: none.
  std::string batch;
  /// Short label in the run and mc one-line outputs (a fraction prints as %); empty: not shown.
  std::string label;
};

}  // namespace flocksim
