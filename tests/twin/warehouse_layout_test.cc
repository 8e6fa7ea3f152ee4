#include "twin/warehouse_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "control/execution_config.h"
#include "control/knowledge.h"
#include "tests/mujoco_fixture.h"
#include "twin/cell.h"
#include "twin/cell_config.h"

namespace conchrc::twin {
namespace {

class WarehouseLayoutTest : public testing::MujocoTest {};

CellConfig WithObjects(int count) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  config.objects.count = count;
  config.objects.labels.clear();
  return config;
}

double DistanceToRectangle(const Eigen::Vector2d& point, const Eigen::Vector2d& center,
                           const Eigen::Vector2d& half) {
  return ((point - center).cwiseAbs() - half).cwiseMax(0.0).norm();
}

// Distance from `point` to the segment from `a` to `b`.
double DistanceToSegment(const Eigen::Vector2d& point, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((point - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (point - (a + t * ab)).norm();
}

// The shipped cell's four objects stand where objects.seed 1 put them before the rows existed:
// the default run's events (md5 6b372799...) depend on these places.
TEST_F(WarehouseLayoutTest, TheDefaultFourStandWhereTheSeedPutThem) {
  const Cell cell = Cell::Build(LoadCellConfig(DefaultCellPath()));
  const std::vector<Eigen::Vector2d> expected = {{3.163688444, 2.107101315},
                                                 {3.025229074, 2.360971923},
                                                 {4.093629657, 2.280718491},
                                                 {3.762277462, 2.455877719}};
  ASSERT_EQ(cell.objects().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR((cell.objects()[i].home_position.head<2>() - expected[i]).norm(), 0.0, 1e-8) << i;
  }
  const int area = mj_name2id(&cell.model(), mjOBJ_GEOM, "warehouse_area");
  EXPECT_DOUBLE_EQ(cell.model().geom_size[3 * area], 0.7);  // the file's 1.4 x 1.0 m
  EXPECT_DOUBLE_EQ(cell.model().geom_size[3 * area + 1], 0.5);
}

// 32, the most objects a cell may have, were refused by the shipped warehouse (its random draws
// jam at 13 to 17). In rows they compile, stand inside the marked area, apart and clear of the
// furniture; the youBot's base can stop beside each one (execution.youbot_reach_ahead short of it
// on the line from where it stands) off the table, and, fetched nearest first from where the base
// stands (its start, then the hand-over spot it comes back from), no object left lies in the
// base's path to that stop or under it there. (The planner takes the quickest forecast, not
// necessarily the nearest; the seed-1 run of 32 completed: docs/benchmarks.md, session 19.)
TEST_F(WarehouseLayoutTest, TheMostObjectsStandInRowsTheYoubotReaches) {
  const CellConfig config = WithObjects(control::kMaxObjects);
  const Cell cell = Cell::Build(config);
  const mjModel& m = cell.model();
  ASSERT_EQ(static_cast<int>(cell.objects().size()), control::kMaxObjects);

  const int area = mj_name2id(&m, mjOBJ_GEOM, "warehouse_area");
  ASSERT_GE(area, 0);
  const Eigen::Vector2d area_center(m.geom_pos[3 * area], m.geom_pos[3 * area + 1]);
  const Eigen::Vector2d area_half(m.geom_size[3 * area], m.geom_size[3 * area + 1]);
  std::vector<Eigen::Vector2d> objects;
  for (const CellObject& object : cell.objects()) {
    ASSERT_GE(object.body, 0);
    const Eigen::Vector2d place = object.home_position.head<2>();
    EXPECT_LE(DistanceToRectangle(place, area_center, area_half), 0.0) << object.name;
    EXPECT_GE(DistanceToRectangle(place, config.table_position.head<2>(),
                                  config.table_size.head<2>() / 2),
              kFurnitureClearance);
    for (const BoxConfig& box : config.boxes) {
      EXPECT_GE(DistanceToRectangle(place, box.position.head<2>(), box.size.head<2>() / 2),
                kFurnitureClearance);
    }
    for (const Eigen::Vector2d& other : objects) {
      EXPECT_GE((other - place).norm(), config.objects.min_separation - 1e-9) << object.name;
    }
    objects.push_back(place);
  }

  // The base's footprint from the model: the youBot's base_link box, about its centre.
  const int base_geom = [&] {
    const int body = mj_name2id(&m, mjOBJ_BODY, "base_link");
    for (int g = 0; g < m.ngeom; ++g) {
      if (m.geom_bodyid[g] == body && m.geom_type[g] == mjGEOM_BOX && m.geom_contype[g] != 0) {
        return g;
      }
    }
    return -1;
  }();
  ASSERT_GE(base_geom, 0);
  const double base_radius = std::hypot(m.geom_size[3 * base_geom], m.geom_size[3 * base_geom + 1]);
  const double reach = control::ExecutionConfig{}.youbot_reach_ahead;
  const double clear = base_radius + config.objects.radius;  // the base turning anywhere
  const control::PlanarPose spot = cell.places().robots.youbot_handover_spot;
  Eigen::Vector2d base = config.robots[1].position.head<2>();  // the youBot's start
  ASSERT_EQ(config.robots[1].name, "youbot");
  std::vector<Eigen::Vector2d> left = objects;
  while (!left.empty()) {
    const auto nearest = std::min_element(left.begin(), left.end(), [&](auto& a, auto& b) {
      return (a - base).norm() < (b - base).norm();
    });
    const Eigen::Vector2d target = *nearest;
    left.erase(nearest);
    const Eigen::Vector2d stop = target - reach * (target - base).normalized();
    for (const Eigen::Vector2d& other : left) {
      EXPECT_GE(DistanceToSegment(other, base, stop), clear)
          << "object at " << other.transpose() << " in the way to " << target.transpose();
    }
    EXPECT_GE(
        DistanceToRectangle(stop, config.table_position.head<2>(), config.table_size.head<2>() / 2),
        base_radius);
    base = Eigen::Vector2d(spot.x, spot.y);  // it carries the object to the operator
  }
}

TEST_F(WarehouseLayoutTest, CountsTheRandomDrawsFitKeepTheirDrawsAndMoreStandInRows) {
  for (const int count : {1, 4, 8, 12}) {
    std::mt19937_64 random(1);
    EXPECT_FALSE(LayOutWarehouse(WithObjects(count), random).rows) << count;
  }
  for (const int count : {16, 20, 32}) {
    std::mt19937_64 random(1);
    const WarehouseLayout layout = LayOutWarehouse(WithObjects(count), random);
    EXPECT_TRUE(layout.rows) << count;
    EXPECT_EQ(static_cast<int>(layout.places.size()), count);
  }
  // up to 20 the rows fit the marked area as the file gives it (1.2 x 0.8 m inside its edge)
  std::mt19937_64 random(1);
  const WarehouseLayout twenty = LayOutWarehouse(WithObjects(20), random);
  EXPECT_EQ(twenty.area_size, WithObjects(20).warehouse_size);
}

// Rows that would reach the table are refused, naming the key and what is in the way.
TEST_F(WarehouseLayoutTest, RowsThatReachTheFurnitureAreRefused) {
  CellConfig config = WithObjects(30);
  config.objects.min_separation = 1.0;
  std::mt19937_64 random(1);
  try {
    LayOutWarehouse(config, random);
    FAIL();
  } catch (const CellConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("objects.count: 30"), std::string::npos) << message;
    EXPECT_NE(message.find(" m from "), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace conchrc::twin
