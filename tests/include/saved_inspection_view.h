// Test helper: an inspection view saved from the scenario (tests/data/perception/<folder>/
// <name>.png) with the object mask the inspector was given (<name>_mask.png), and the
// inspector configured as app/scenario/inspection_station.cc configures it.
#pragma once

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>

#include "perception/defect_inspector.h"

namespace conchrc::testing {

struct SavedInspectionView {
  cv::Mat image, mask;
};

inline SavedInspectionView LoadSavedInspectionView(const std::string& folder,
                                                   const std::string& name) {
  const std::string base =
      std::string(CONCHRC_TEST_DATA_DIR) + "/perception/" + folder + "/" + name;
  SavedInspectionView view{cv::imread(base + ".png", cv::IMREAD_COLOR),
                           cv::imread(base + "_mask.png", cv::IMREAD_GRAYSCALE)};
  EXPECT_FALSE(view.image.empty()) << base;
  EXPECT_EQ(view.mask.size(), view.image.size()) << base;
  return view;
}

// The scenario's inspector (tag mode unless `mode` says otherwise): the cell's 2 cm x 10 cm
// cylinders, six views.
inline perception::DefectInspectorConfig ScenarioInspectorConfig(
    perception::InspectionMode mode = perception::InspectionMode::kTag) {
  perception::DefectInspectorConfig config;
  config.mode = mode;
  config.max_views = 6;
  config.visual.object_aspect = 0.10 / (2.0 * 0.02);
  return config;
}

}  // namespace conchrc::testing
