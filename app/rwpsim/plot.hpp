#pragma once
/// Offscreen figures for --plot (QCustomPlot; only when built with Qt, RWP_HAVE_QT).
/// The file type follows the extension: .png or .pdf. Throws std::runtime_error on failure or
/// when built without Qt.

#include "core/sim/simulator.hpp"

#include <string>
#include <vector>

namespace rwpsim {

/// Paper layout (Figs. 5, 6, 9, 10): alpha with +-alpha_max and alpha_ref; the barrier value
/// (h(x) or B_d); u and u_nom. Plots the true state.
void plotRun(const rwp::sim::Scenario& s, const rwp::sim::RunResult& r, const std::string& path,
             const std::string& title);

/// Sweep figure: max |alpha| (with alpha_max, log scale) and the QP-active fraction and the
/// number of violating samples against the parameter (log x axis if logX).
void plotSweep(const std::string& param, const std::vector<double>& values,
               const std::vector<rwp::sim::Metrics>& metrics, const std::string& path,
               const std::string& title, bool logX);

/// True when path ends in .png or .pdf (case-insensitive).
[[nodiscard]] bool isPlotPath(const std::string& path);

} // namespace rwpsim
