/**
 * @file csv_io.hpp
 * @brief CSV files of planned paths: the benchmark `paths.csv` and single-path files.
 *
 * `paths.csv`: header `id,seq,x,y,yaw`, one row per path point, `seq` from 0 within each id;
 * x and y [m] with 4 decimals, yaw [rad] with 6 decimals.
 * Single-path file: header `seq,x,y,yaw,kappa` with kappa [1/m] from discrete_curvature().
 * `summary.csv` of a benchmark run: header starting `id,status,time_ms`, one row per query
 * (read_bench_summary() takes the columns it knows by name and ignores the rest).
 * Readers accept extra columns after (or between) the required ones, CRLF line ends, blank lines
 * and `#` comment lines; errors name the line number.
 */
#pragma once

#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ffrs_core/types.hpp"

namespace ffrs::io {

/// @brief A path tagged with the id of the query it answers.
struct QueryPath {
  int id = 0;
  ffrs::Path path;
};

/// @brief Writes the `paths.csv` header line `id,seq,x,y,yaw`.
bool write_paths_csv_header(std::ostream& os, std::string* error);

/// @brief Appends the rows of one path to a `paths.csv` stream; fails on non-finite poses.
bool write_paths_csv_rows(std::ostream& os, int id, const ffrs::Path& path, std::string* error);

/// @brief Writes a complete `paths.csv` file (header plus every path in order).
bool write_paths_csv(const std::string& csv_path, const std::vector<QueryPath>& paths,
                     std::string* error);

/// @brief Reads `paths.csv`; rows of one id must be contiguous with seq = 0, 1, 2, ...
std::optional<std::vector<QueryPath>> read_paths_csv(const std::string& csv_path,
                                                     std::string* error);

/// @brief As read_paths_csv(), from a stream; `source_name` prefixes error messages.
std::optional<std::vector<QueryPath>> read_paths_csv(std::istream& in,
                                                     const std::string& source_name,
                                                     std::string* error);

/// @brief One row of a benchmark run's `summary.csv`.
struct BenchSummaryRow {
  int id = 0;
  std::string status;            ///< `ok`, `no_path` or `error`
  double time_ms = 0.0;          ///< [ms] wall time of the query
  double length_m = 0.0;         ///< [m] column `length_m`; 0 when absent or empty
  int smoother_iterations = -1;  ///< column `smoother_iterations`; -1 when absent
};

/// @brief Reads a `summary.csv` (columns id, status, time_ms required; length_m and
/// smoother_iterations when present, by header name; later quoted columns are not read).
std::optional<std::vector<BenchSummaryRow>> read_bench_summary(const std::string& csv_path,
                                                               std::string* error);

/// @brief Writes one path as `seq,x,y,yaw,kappa`; fails on non-finite poses.
bool write_path_csv(std::ostream& os, const ffrs::Path& path, std::string* error);

/// @brief Writes one path as a `seq,x,y,yaw,kappa` file.
bool write_path_csv(const std::string& csv_path, const ffrs::Path& path, std::string* error);

/// @brief Reads a single-path file with columns `seq,x,y,yaw[,...]` (seq = 0, 1, 2, ...).
std::optional<ffrs::Path> read_path_csv(const std::string& csv_path, std::string* error);

/// @brief As read_path_csv(), from a stream; `source_name` prefixes error messages.
std::optional<ffrs::Path> read_path_csv(std::istream& in, const std::string& source_name,
                                        std::string* error);

}  // namespace ffrs::io
