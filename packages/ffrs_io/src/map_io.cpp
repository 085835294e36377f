#include "ffrs_io/map_io.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "text_util.hpp"

namespace ffrs::io {
namespace {

namespace fs = std::filesystem;
using detail::fail;

// ---------------------------------------------------------------------------------------------
// PGM reading

// Streams through a PGM header: whitespace and '#' comments separate the tokens.
class PgmReader {
 public:
  explicit PgmReader(std::istream& in) : in_(in) {}

  void skip_space_and_comments() {
    while (true) {
      const int c = in_.peek();
      if (c == std::char_traits<char>::eof()) return;
      if (c == '#') {
        while (in_.peek() != std::char_traits<char>::eof() && in_.get() != '\n') {
        }
      } else if (std::isspace(c)) {
        in_.get();
      } else {
        return;
      }
    }
  }

  // Reads an unsigned decimal number; false if there is none or it exceeds `limit`.
  // `too_big` is set when the digits overflow `limit`.
  bool read_uint(std::int64_t limit, std::int64_t* value, bool* too_big) {
    skip_space_and_comments();
    *too_big = false;
    std::int64_t v = 0;
    int digits = 0;
    while (std::isdigit(in_.peek())) {
      const int d = in_.get() - '0';
      if (v <= limit) v = v * 10 + d;  // once past `limit`, stop growing (no overflow)
      ++digits;
    }
    if (digits == 0) return false;
    if (v > limit) {
      *too_big = true;
      return false;
    }
    *value = v;
    return true;
  }

  std::istream& stream() { return in_; }

 private:
  std::istream& in_;
};

// Raw 8-bit image, row 0 at the top.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 255;
  std::vector<std::uint8_t> pixels;
};

bool read_pgm(const std::string& path, PgmImage* img, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(error, "cannot open PGM image '" + path + "'");
  const std::string where = "PGM image '" + path + "': ";

  char magic[2] = {0, 0};
  in.read(magic, 2);
  if (in.gcount() != 2 || magic[0] != 'P' || (magic[1] != '5' && magic[1] != '2')) {
    std::string got;
    for (int k = 0; k < in.gcount(); ++k) {
      got += std::isprint(static_cast<unsigned char>(magic[k])) ? magic[k] : '?';
    }
    return fail(error,
                where + "bad magic '" + got + "' (expected P5 binary or P2 ASCII 8-bit graymap)");
  }
  const bool binary = magic[1] == '5';
  PgmReader reader(in);

  // Dimensions: bounded by GridMap's cell limit before anything is allocated.
  const std::int64_t max_cells = ffrs::GridMap::kDefaultMaxCells;
  std::int64_t w = 0, h = 0, maxval = 0;
  bool too_big = false;
  if (!reader.read_uint(max_cells, &w, &too_big) || !reader.read_uint(max_cells, &h, &too_big)) {
    if (too_big) {
      return fail(error,
                  where + "image is too large (more than " + std::to_string(max_cells) + " cells)");
    }
    return fail(error, where + "missing or malformed width/height in header");
  }
  if (w <= 0 || h <= 0) return fail(error, where + "width and height must be positive");
  if (w * h > max_cells) {
    return fail(error, where + "image of " + std::to_string(w) + " x " + std::to_string(h) +
                           " pixels is too large (limit " + std::to_string(max_cells) + " cells)");
  }
  if (!reader.read_uint(1'000'000, &maxval, &too_big)) {
    if (too_big) return fail(error, where + "maxval is too large (only 8-bit images, <= 255)");
    return fail(error, where + "missing or malformed maxval in header");
  }
  if (maxval < 1 || maxval > 255) {
    return fail(error, where + "maxval " + std::to_string(maxval) +
                           " not supported (only 8-bit images with maxval in 1..255)");
  }

  img->width = static_cast<int>(w);
  img->height = static_cast<int>(h);
  img->maxval = static_cast<int>(maxval);
  const std::size_t n = static_cast<std::size_t>(w * h);
  img->pixels.assign(n, 0);

  if (binary) {
    // Exactly one whitespace character separates maxval from the raster.
    const int sep = in.get();
    if (sep == std::char_traits<char>::eof()) {
      return fail(error,
                  where + "truncated pixel data: expected " + std::to_string(n) + " bytes, got 0");
    }
    if (!std::isspace(sep)) return fail(error, where + "no whitespace after maxval in header");
    in.read(reinterpret_cast<char*>(img->pixels.data()), static_cast<std::streamsize>(n));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got != n) {
      return fail(error, where + "truncated pixel data: expected " + std::to_string(n) +
                             " bytes, got " + std::to_string(got));
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (img->pixels[k] > maxval) {
        return fail(error, where + "pixel " + std::to_string(k) + " has value " +
                               std::to_string(img->pixels[k]) + " > maxval " +
                               std::to_string(maxval));
      }
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      std::int64_t v = 0;
      if (!reader.read_uint(maxval, &v, &too_big)) {
        if (too_big) {
          return fail(error, where + "pixel " + std::to_string(k) + " exceeds maxval " +
                                 std::to_string(maxval));
        }
        reader.skip_space_and_comments();
        if (in.peek() == std::char_traits<char>::eof()) {
          return fail(error, where + "truncated pixel data: expected " + std::to_string(n) +
                                 " values, got " + std::to_string(k));
        }
        return fail(error, where + "malformed pixel value at index " + std::to_string(k));
      }
      img->pixels[k] = static_cast<std::uint8_t>(v);
    }
  }
  if (in.bad()) return fail(error, where + "read error");
  return true;
}

bool valid_threshold(double t) { return std::isfinite(t) && t >= 0.0 && t <= 1.0; }

// ---------------------------------------------------------------------------------------------
// YAML helpers: each returns false with a message naming the key.

std::string scalar_text(const YAML::Node& node) {
  return node.IsScalar() ? node.Scalar() : std::string("<not a scalar>");
}

bool get_double(const YAML::Node& root, const char* key, double* out, std::string* error,
                const std::string& where) {
  const YAML::Node node = root[key];
  if (!node.IsDefined() || node.IsNull()) return fail(error, where + "missing key '" + key + "'");
  if (!node.IsScalar()) return fail(error, where + "key '" + key + "' must be a number");
  try {
    *out = node.as<double>();
  } catch (const YAML::Exception&) {
    return fail(error,
                where + "key '" + key + "' must be a number, got " + detail::quoted(node.Scalar()));
  }
  if (!std::isfinite(*out)) {
    return fail(error,
                where + "key '" + key + "' must be finite, got " + detail::quoted(node.Scalar()));
  }
  return true;
}

bool get_negate(const YAML::Node& root, bool* out, std::string* error, const std::string& where) {
  const YAML::Node node = root["negate"];
  if (!node.IsDefined() || node.IsNull()) {
    *out = false;
    return true;
  }
  if (node.IsScalar()) {
    const std::string s = node.Scalar();
    if (s == "0" || s == "1") {
      *out = s == "1";
      return true;
    }
    try {
      *out = node.as<bool>();
      return true;
    } catch (const YAML::Exception&) {
    }
  }
  return fail(error,
              where + "key 'negate' must be 0 or 1, got " + detail::quoted(scalar_text(node)));
}

std::optional<ffrs::GridMap> load_map_yaml_impl(const std::string& yaml_path, std::string* error) {
  auto none = [&](std::string msg) -> std::optional<ffrs::GridMap> {
    fail(error, std::move(msg));
    return std::nullopt;
  };
  const std::string where = "map '" + yaml_path + "': ";
  std::error_code ec;
  if (!fs::is_regular_file(yaml_path, ec)) return none("map file '" + yaml_path + "' not found");

  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    return none(where + "YAML error: " + e.what());
  }
  if (!root.IsMap()) return none(where + "not a YAML mapping");

  // image
  const YAML::Node image = root["image"];
  if (!image.IsDefined() || image.IsNull()) return none(where + "missing key 'image'");
  if (!image.IsScalar() || image.Scalar().empty()) {
    return none(where + "key 'image' must be a file name");
  }
  fs::path image_path(image.Scalar());
  if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;

  // resolution
  double resolution = 0.0;
  if (!get_double(root, "resolution", &resolution, error, where)) return std::nullopt;
  if (resolution <= 0.0) {
    return none(where + "key 'resolution' must be positive, got " +
                detail::quoted(root["resolution"].Scalar()));
  }

  // origin: [x, y, yaw]
  const YAML::Node origin = root["origin"];
  if (!origin.IsDefined() || origin.IsNull()) return none(where + "missing key 'origin'");
  if (!origin.IsSequence() || origin.size() != 3) {
    return none(where + "key 'origin' must be a list [x, y, yaw]");
  }
  double o[3];
  for (std::size_t k = 0; k < 3; ++k) {
    const YAML::Node v = origin[k];
    bool ok = v.IsScalar();
    if (ok) {
      try {
        o[k] = v.as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok || !std::isfinite(o[k])) {
      return none(where + "key 'origin' must hold three finite numbers [x, y, yaw]");
    }
  }
  if (o[2] != 0.0) {
    return none(where + "origin yaw != 0 is not supported (got " +
                detail::quoted(origin[2].Scalar()) + ")");
  }

  // thresholds, negate, mode
  double occupied_thresh = 0.0, free_thresh = 0.0;
  if (!get_double(root, "occupied_thresh", &occupied_thresh, error, where)) return std::nullopt;
  if (!get_double(root, "free_thresh", &free_thresh, error, where)) return std::nullopt;
  bool negate = false;
  if (!get_negate(root, &negate, error, where)) return std::nullopt;
  const YAML::Node mode = root["mode"];
  if (mode.IsDefined() && !mode.IsNull()) {
    const std::string m = mode.IsScalar() ? mode.Scalar() : std::string();
    // `scale` and `raw` keep their thresholds' meaning here: the planner only needs blocked/free.
    if (m != "trinary" && m != "scale" && m != "raw") {
      return none(where + "key 'mode' must be trinary, scale or raw, got " +
                  detail::quoted(scalar_text(mode)));
    }
  }

  std::string sub_error;
  auto map = load_pgm_grid(image_path.string(), resolution, {o[0], o[1]}, occupied_thresh,
                           free_thresh, negate, &sub_error);
  if (!map) return none(where + sub_error);
  return map;
}

// ---------------------------------------------------------------------------------------------
// Writing

// Shortest "%.*g" text that reads back as exactly `v`.
std::string exact_number(double v) {
  char buf[64];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string yaml_double_quoted(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  q += '"';
  return q;
}

}  // namespace

std::optional<ffrs::GridMap> load_pgm_grid(const std::string& pgm_path, double resolution,
                                           ffrs::Point2 origin, double occupied_thresh,
                                           double free_thresh, bool negate, std::string* error) {
  auto none = [&](std::string msg) -> std::optional<ffrs::GridMap> {
    fail(error, std::move(msg));
    return std::nullopt;
  };
  try {
    if (!std::isfinite(resolution) || resolution <= 0.0) {
      return none("resolution must be finite and positive");
    }
    if (!std::isfinite(origin.x) || !std::isfinite(origin.y)) {
      return none("origin must be finite");
    }
    if (!valid_threshold(occupied_thresh)) return none("occupied_thresh must be in [0, 1]");
    if (!valid_threshold(free_thresh)) return none("free_thresh must be in [0, 1]");
    if (free_thresh > occupied_thresh) {
      return none("free_thresh (" + exact_number(free_thresh) +
                  ") must not exceed occupied_thresh (" + exact_number(occupied_thresh) + ")");
    }
    PgmImage img;
    if (!read_pgm(pgm_path, &img, error)) return std::nullopt;

    // Per-value lookup table: occupancy p from the value rescaled to 0..255 (map_server's rule).
    std::uint8_t blocked_for_value[256];
    for (int v = 0; v < 256; ++v) {
      const double v255 = img.maxval == 255 ? v : v * 255.0 / img.maxval;
      const double p = negate ? v255 / 255.0 : (255.0 - v255) / 255.0;
      const bool occupied = p > occupied_thresh;
      const bool free = !occupied && p < free_thresh;
      blocked_for_value[v] = free ? 0 : 1;  // occupied and unknown are both blocked
    }

    const int w = img.width, h = img.height;
    std::vector<std::uint8_t> cells(img.pixels.size());
    for (int r = 0; r < h; ++r) {
      const int j = h - 1 - r;  // image row 0 is the top of the map
      const std::uint8_t* src = img.pixels.data() + static_cast<std::size_t>(r) * w;
      std::uint8_t* dst = cells.data() + static_cast<std::size_t>(j) * w;
      for (int i = 0; i < w; ++i) dst[i] = blocked_for_value[src[i]];
    }
    std::string sub_error;
    auto map = ffrs::GridMap::create(w, h, resolution, origin, std::move(cells), &sub_error);
    if (!map) return none("PGM image '" + pgm_path + "': " + sub_error);
    return map;
  } catch (const std::exception& e) {
    return none("PGM image '" + pgm_path + "': " + e.what());
  }
}

std::optional<ffrs::GridMap> load_map_yaml(const std::string& yaml_path, std::string* error) {
  try {
    return load_map_yaml_impl(yaml_path, error);
  } catch (const std::exception& e) {
    fail(error, "map '" + yaml_path + "': " + e.what());
    return std::nullopt;
  }
}

bool save_map_yaml(const ffrs::GridMap& map, const std::string& yaml_path, std::string* error) {
  try {
    const fs::path yaml(yaml_path);
    if (yaml.filename().empty())
      return fail(error, "map YAML path '" + yaml_path + "' has no file name");
    fs::path pgm = yaml;
    pgm.replace_extension(".pgm");
    if (pgm == yaml) return fail(error, "map YAML path '" + yaml_path + "' must not end in .pgm");

    const int w = map.width(), h = map.height();
    {
      std::ofstream out(pgm, std::ios::binary | std::ios::trunc);
      if (!out) return fail(error, "cannot write PGM image '" + pgm.string() + "'");
      out << "P5\n# ffrs_io occupancy grid: 0 = blocked, 254 = free\n"
          << w << ' ' << h << "\n255\n";
      std::vector<char> row(static_cast<std::size_t>(w));
      for (int r = 0; r < h; ++r) {
        const int j = h - 1 - r;  // top row first
        for (int i = 0; i < w; ++i) row[i] = static_cast<char>(map.blocked(i, j) ? 0 : 254);
        out.write(row.data(), static_cast<std::streamsize>(row.size()));
      }
      out.close();
      if (!out) return fail(error, "error writing PGM image '" + pgm.string() + "'");
    }
    {
      std::ofstream out(yaml, std::ios::trunc);
      if (!out) return fail(error, "cannot write map YAML '" + yaml_path + "'");
      out << "image: " << yaml_double_quoted(pgm.filename().string()) << '\n'
          << "resolution: " << exact_number(map.resolution()) << '\n'
          << "origin: [" << exact_number(map.origin().x) << ", " << exact_number(map.origin().y)
          << ", 0.0]\n"
          << "negate: 0\n"
          << "occupied_thresh: " << exact_number(kDefaultOccupiedThresh) << '\n'
          << "free_thresh: " << exact_number(kDefaultFreeThresh) << '\n'
          << "mode: trinary\n";
      out.close();
      if (!out) return fail(error, "error writing map YAML '" + yaml_path + "'");
    }
    return true;
  } catch (const std::exception& e) {
    return fail(error, "saving map '" + yaml_path + "': " + e.what());
  }
}

}  // namespace ffrs::io
