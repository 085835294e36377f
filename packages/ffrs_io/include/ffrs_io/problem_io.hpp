/**
 * @file problem_io.hpp
 * @brief The benchmark problem format: problem.yaml (map, robot, kappa_max) plus queries.csv.
 *
 * @code{.yaml}
 * map: field.yaml                                       # relative to this file's folder
 * robot: { length: 3.0, width: 2.0, rear_overhang: 0.5 }  # [m], each key optional
 * kappa_max: 0.2                                        # [1/m], optional
 * queries: queries.csv                                  # relative to this file's folder
 * @endcode
 * queries.csv has the header `id,sx,sy,syaw,gx,gy,gyaw` ([m], [m], [rad], map frame; the columns
 * may come in any order and extra columns are ignored).
 */
#pragma once

#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::io {

/// @brief One planning query: rear-axle start and goal poses ([m], [rad]).
struct Query {
  int id = 0;
  ffrs::Pose2D start{};
  ffrs::Pose2D goal{};
};

/// @brief A benchmark problem with every path resolved relative to the problem file.
struct Problem {
  std::string map_yaml;     ///< path of the map_server YAML (absolute if the problem path was)
  std::string queries_csv;  ///< path of the queries file the queries were read from
  ffrs::RobotModel robot{};
  std::vector<Query> queries;
};

/**
 * @brief Loads problem.yaml and the queries CSV it names.
 *
 * Required keys: `map`, `queries`. Optional: `robot` (a mapping with `length`, `width`,
 * `rear_overhang` and possibly `kappa_max`) and a top-level `kappa_max`; missing values keep the
 * ffrs::RobotModel defaults. Unknown keys are ignored; bad values (not a number, NaN, negative,
 * or rejected by ffrs::validate()) give an error naming the key. The map file must exist but is
 * not loaded (see load_map_yaml()).
 * @param problem_yaml  path of problem.yaml
 * @param error         receives a human-readable reason when the result is empty (may be null)
 * @return the problem, or std::nullopt on any error; never throws
 */
std::optional<Problem> load_problem(const std::string& problem_yaml, std::string* error);

/**
 * @brief Reads a queries CSV file (see the file comment for the format).
 *
 * Blank lines and lines starting with `#` are skipped. Errors name the file and line number.
 * Query ids must be unique.
 */
std::optional<std::vector<Query>> load_queries_csv(const std::string& csv_path, std::string* error);

/// @brief As load_queries_csv(), reading from a stream; `source_name` prefixes error messages.
std::optional<std::vector<Query>> parse_queries_csv(std::istream& in,
                                                    const std::string& source_name,
                                                    std::string* error);

}  // namespace ffrs::io
