/**
 * @file svg_plot.hpp
 * @brief Paper-style SVG figures of planned paths: the map with paths, footprints and the
 *        start/goal arrows on top, and the curvature along each path in a panel below.
 */
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ffrs_core/grid_map.hpp"
#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::io {

/// @brief One path to draw.
struct PlotPath {
  std::string label;  ///< legend text
  std::string color;  ///< any SVG colour ("#1f77b4", "red"); empty = a default palette
  ffrs::Path poses;   ///< rear-axle poses in the map frame
  bool draw_footprints = false;
  double footprint_spacing = 5.0;  ///< [m] of arc length between drawn footprints (> 0)
};

/// @brief Everything a figure shows besides the map.
struct PlotInput {
  std::string title;
  std::vector<PlotPath> paths;
  std::optional<ffrs::Pose2D> start;  ///< drawn as a green arrow with a dashed footprint
  std::optional<ffrs::Pose2D> goal;   ///< drawn as a red arrow with a dashed footprint
  double kappa_max = 0.2;             ///< [1/m] dashed limit line in the curvature panel
  ffrs::Footprint footprint{};        ///< robot rectangle for footprints and start/goal
  bool curvature_panel = true;        ///< draw the curvature-vs-arc-length panel
};

/**
 * @brief Renders the figure as an SVG document.
 *
 * The map is scaled to about 1200 px wide (at most 1800 px high), y pointing up; blocked cells
 * are drawn as rectangles merged along rows and across identical consecutive rows. The curvature
 * panel plots discrete_curvature() at interior points against arc length [m], clipped at the top
 * of the panel. At most 1000 footprints are drawn per path (the spacing grows if needed).
 * @return the document, or std::nullopt with `error` set on invalid input (non-finite poses,
 *         non-positive footprint spacing or kappa_max)
 */
std::optional<std::string> render_plan_svg(const ffrs::GridMap& map, const PlotInput& in,
                                           std::string* error);

/// @brief Renders the figure (see render_plan_svg()) and writes it to `svg_path`.
bool write_plan_svg(const std::string& svg_path, const ffrs::GridMap& map, const PlotInput& in,
                    std::string* error);

/// @brief True when an executable `rsvg-convert` is found on PATH.
bool rsvg_convert_available();

/**
 * @brief Converts an SVG file to PNG by running `rsvg-convert -o png_path svg_path`.
 * @return false with `error` set (including the tool's output) when the tool is missing or fails
 */
bool svg_to_png(const std::string& svg_path, const std::string& png_path, std::string* error);

}  // namespace ffrs::io
