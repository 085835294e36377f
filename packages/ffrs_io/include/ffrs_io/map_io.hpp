/**
 * @file map_io.hpp
 * @brief Reading and writing occupancy grids in the ROS map_server format (YAML + PGM).
 *
 * The YAML file names a PGM image whose row 0 is the TOP of the map (highest y); image row r
 * becomes grid row j = height - 1 - r. A pixel value v gives the occupancy
 * p = (255 - v) / 255 (or v / 255 with `negate: 1`); the cell is occupied if
 * p > occupied_thresh, free if p < free_thresh and unknown otherwise. Occupied and unknown cells
 * are both stored as blocked in ffrs::GridMap.
 */
#pragma once

#include <optional>
#include <string>

#include "ffrs_core/grid_map.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::io {

/// map_server's customary thresholds, also written by save_map_yaml().
inline constexpr double kDefaultOccupiedThresh = 0.65;
inline constexpr double kDefaultFreeThresh = 0.196;

/**
 * @brief Loads a map_server YAML file and the PGM image it names.
 *
 * Required keys: `image` (relative to the YAML file's folder, or absolute), `resolution`
 * [m/cell], `origin: [x, y, yaw]` ([m], [m], [rad]; the lower-left corner of the lower-left
 * pixel; yaw must be 0), `occupied_thresh`, `free_thresh`. Optional: `negate` (0/1 or a boolean,
 * default 0) and `mode` (`trinary`, the default; `scale` and `raw` are accepted and read with the
 * same thresholds). Unknown keys are ignored.
 * @param yaml_path  path of the YAML file
 * @param error      receives a human-readable reason when the result is empty (may be null)
 * @return the grid, or std::nullopt on any error; never throws
 */
std::optional<ffrs::GridMap> load_map_yaml(const std::string& yaml_path, std::string* error);

/**
 * @brief Loads a PGM image (binary P5 or ASCII P2, maxval <= 255) as an occupancy grid.
 *
 * Header comments (`#` to end of line) are allowed. When maxval < 255 the pixel values are first
 * rescaled to 0..255.
 * @param pgm_path         image file
 * @param resolution       cell edge [m] (finite, > 0)
 * @param origin           lower-left corner of the lower-left pixel in the map frame [m]
 * @param occupied_thresh  occupancy above which a cell is occupied, in [0, 1]
 * @param free_thresh      occupancy below which a cell is free, in [0, occupied_thresh]
 * @param negate           true: p = v / 255 instead of (255 - v) / 255
 * @param error            receives a human-readable reason when the result is empty (may be null)
 * @return the grid, or std::nullopt on any error; never throws
 */
std::optional<ffrs::GridMap> load_pgm_grid(const std::string& pgm_path, double resolution,
                                           ffrs::Point2 origin, double occupied_thresh,
                                           double free_thresh, bool negate, std::string* error);

/**
 * @brief Writes `map` as a map_server YAML file plus a binary PGM (0 = blocked, 254 = free).
 *
 * The image is written next to the YAML file with the same stem and the extension `.pgm`
 * (`dir/field.yaml` -> `dir/field.pgm`) and referenced by its file name, with the default
 * thresholds, `negate: 0` and `mode: trinary`, so load_map_yaml() returns the same grid.
 * @return false and sets `error` when a file cannot be written
 */
bool save_map_yaml(const ffrs::GridMap& map, const std::string& yaml_path, std::string* error);

}  // namespace ffrs::io
