#include "twin/warehouse_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "twin/urdf_to_mjcf.h"

namespace conchrc::twin {
namespace {

// Objects keep this far inside the marked area's edges [m].
constexpr double kEdge = 0.1;

// Seeded uniform draws, each at least min_separation from those before; nullopt when an object
// finds no place in kTriesPerObject draws.
std::optional<std::vector<Eigen::Vector2d>> DrawAtRandom(const CellConfig& config,
                                                         const Eigen::Vector2d& half,
                                                         std::mt19937_64& random) {
  const ObjectsConfig& objects = config.objects;
  std::uniform_real_distribution<double> ux(-half.x(), half.x()), uy(-half.y(), half.y());
  std::vector<Eigen::Vector2d> placed;
  constexpr int kTriesPerObject = 2000;
  for (int i = 0; i < objects.count; ++i) {
    bool ok = false;
    for (int attempt = 0; attempt < kTriesPerObject && !ok; ++attempt) {
      const Eigen::Vector2d candidate =
          config.warehouse_center + Eigen::Vector2d(ux(random), uy(random));
      ok = std::all_of(placed.begin(), placed.end(), [&](const Eigen::Vector2d& other) {
        return (other - candidate).norm() >= objects.min_separation;
      });
      if (ok) placed.push_back(candidate);
    }
    if (!ok) return std::nullopt;
  }
  return placed;
}

// Distance from `point` to the axis-aligned rectangle of centre `center` and half sides `half`.
double DistanceToRectangle(const Eigen::Vector2d& point, const Eigen::Vector2d& center,
                           const Eigen::Vector2d& half) {
  const Eigen::Vector2d outside = ((point - center).cwiseAbs() - half).cwiseMax(0.0);
  return outside.norm();
}

// What the rows must keep clear of, by name, and how far the nearest object is from it.
struct Obstacle {
  std::string what;
  double distance;
};

std::optional<Obstacle> NearestObstacle(const CellConfig& config,
                                        const std::vector<Eigen::Vector2d>& places) {
  std::optional<Obstacle> nearest;
  const auto consider = [&](const std::string& what, const Eigen::Vector2d& center,
                            const Eigen::Vector2d& half) {
    for (const Eigen::Vector2d& place : places) {
      const double distance = DistanceToRectangle(place, center, half);
      if (!nearest || distance < nearest->distance) nearest = Obstacle{what, distance};
    }
  };
  consider("the table", config.table_position.head<2>(), config.table_size.head<2>() / 2);
  for (const BoxConfig& box : config.boxes) {
    consider("box " + box.name, box.position.head<2>(), box.size.head<2>() / 2);
  }
  for (const RobotConfig& robot : config.robots) {
    consider("robot " + robot.name, robot.position.head<2>(), Eigen::Vector2d::Zero());
  }
  consider("the operator", config.human.position.head<2>(), Eigen::Vector2d::Zero());
  return nearest;
}

// A grid over the inner area: of the column counts whose grid keeps min_separation inside the
// inner area, the one whose rows and columns stand furthest apart, spread over the whole inner
// area; when none does, a grid of the inner area's shape at min_separation, wider than the area.
std::vector<Eigen::Vector2d> Rows(const CellConfig& config, const Eigen::Vector2d& half) {
  const int count = config.objects.count;
  const double separation = config.objects.min_separation;
  const Eigen::Vector2d inner = 2 * half;
  const auto spread = [](double length, int slots) {
    return slots > 1 ? length / (slots - 1) : std::numeric_limits<double>::infinity();
  };
  int columns = 0;
  double widest = 0.0;
  for (int c = 1; c <= count; ++c) {
    const int r = (count + c - 1) / c;
    const double apart = std::min(spread(inner.x(), c), spread(inner.y(), r));
    if (apart > widest) {
      widest = apart;
      columns = c;
    }
  }
  if (widest < separation) {
    columns = std::clamp(
        static_cast<int>(std::ceil(std::sqrt(count * inner.x() / inner.y()) - 1e-9)), 1, count);
  }
  const int rows = (count + columns - 1) / columns;
  const double dx = columns > 1 ? std::max(separation, inner.x() / (columns - 1)) : 0.0;
  const double dy = rows > 1 ? std::max(separation, inner.y() / (rows - 1)) : 0.0;
  std::vector<Eigen::Vector2d> places;
  for (int i = 0; i < count; ++i) {
    const int column = i % columns, row = i / columns;
    places.push_back(config.warehouse_center + Eigen::Vector2d((column - 0.5 * (columns - 1)) * dx,
                                                               (row - 0.5 * (rows - 1)) * dy));
  }
  return places;
}

}  // namespace

WarehouseLayout LayOutWarehouse(const CellConfig& config, std::mt19937_64& random) {
  const Eigen::Vector2d half = config.warehouse_size / 2 - Eigen::Vector2d::Constant(kEdge);
  if (half.x() <= 0 || half.y() <= 0) {
    throw CellConfigError(config.source + ": warehouse.size: expected at least 0.2 m per side");
  }
  WarehouseLayout layout;
  layout.area_center = config.warehouse_center;
  layout.area_size = config.warehouse_size;
  if (std::optional<std::vector<Eigen::Vector2d>> drawn = DrawAtRandom(config, half, random)) {
    layout.places = std::move(*drawn);
    return layout;
  }
  layout.rows = true;
  layout.places = Rows(config, half);
  Eigen::Vector2d low = layout.places.front(), high = layout.places.front();
  for (const Eigen::Vector2d& place : layout.places) {
    low = low.cwiseMin(place);
    high = high.cwiseMax(place);
  }
  // the marked area grows (about its centre) to hold the rows with the random layout's edge
  const Eigen::Vector2d reach = (high - config.warehouse_center)
                                    .cwiseAbs()
                                    .cwiseMax((low - config.warehouse_center).cwiseAbs());
  const Eigen::Vector2d needed = 2 * (reach + Eigen::Vector2d::Constant(kEdge));
  for (int axis = 0; axis < 2; ++axis) {
    // rows spread over the inner area reach its edge to rounding: the area stays as given
    if (needed[axis] > config.warehouse_size[axis] + 1e-9) layout.area_size[axis] = needed[axis];
  }
  if (const std::optional<Obstacle> obstacle = NearestObstacle(config, layout.places);
      obstacle && obstacle->distance < kFurnitureClearance) {
    throw CellConfigError(
        config.source + ": objects.count: " + std::to_string(config.objects.count) +
        " objects do not fit in the warehouse area (" +
        FormatNumbers({config.warehouse_size.x(), config.warehouse_size.y()}) +
        " m) at objects.min_separation " + FormatNumbers({config.objects.min_separation}) +
        " m: in rows, one would stand " + FormatNumbers({obstacle->distance}) + " m from " +
        obstacle->what + " (at least " + FormatNumbers({kFurnitureClearance}) + " m)");
  }
  return layout;
}

}  // namespace conchrc::twin
